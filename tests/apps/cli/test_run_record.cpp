// A run's record tells the truth (issue 11 §5): penetrations are kept, "no pair in range" is
// not a number in a distance column, cycles without a command have no torques, and watchdog
// trips and safe-torque cycles are counted.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "apps/launch/run_record.hpp"

namespace tauguard::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RunRow row(double t, double link_distance, double min_distance, int bridge_mode, bool command) {
  RunRow r;
  r.t = t;
  r.link_distance = link_distance;
  r.min_distance = min_distance;
  r.n_pairs = std::isnan(min_distance) ? 0 : 1;
  r.bridge_mode = bridge_mode;
  r.have_state = r.have_status = true;
  r.have_command = command;
  if (command) r.tau = Eigen::VectorXd::Constant(2, 1.5);
  return r;
}

std::vector<std::string> csvLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(RunRecord, PenetrationsAreKeptInTheSummary) {
  const std::vector<RunRow> rows = {row(0, 0.10, 0.08, 0, true),
                                    row(0.001, -0.02, -0.0327, 0, true),
                                    row(0.002, 0.01, 0.0066, 0, true)};
  const RunSummary s = summariseRun(rows, {"a-b", "left_hand-right_hand", "a-b"});
  EXPECT_DOUBLE_EQ(s.min_distance, -0.0327);
  EXPECT_DOUBLE_EQ(s.min_link_distance, -0.02);
  EXPECT_EQ(s.collisions, 1);
  EXPECT_EQ(s.closest_pair, "left_hand-right_hand");
}

TEST(RunRecord, NoPairInRangeIsNotADistance) {
  const std::vector<RunRow> rows = {row(0, 0.3, kNaN, 0, true), row(0.001, 0.3, kNaN, 0, true)};
  const RunSummary s = summariseRun(rows, {});
  EXPECT_TRUE(std::isnan(s.min_distance)) << s.min_distance;
  // One pair in range later: its distance, not a -1 of the cycles before.
  const std::vector<RunRow> later = {row(0, 0.3, kNaN, 0, true), row(0.001, 0.2, 0.12, 0, true)};
  EXPECT_DOUBLE_EQ(summariseRun(later, {}).min_distance, 0.12);
}

TEST(RunRecord, WatchdogTripsAndSafeCyclesAreCounted) {
  // Safe at the start (before the first command: not a trip), running, two trips.
  const std::vector<RunRow> rows = {row(0, 0.2, 0.1, 1, false), row(1, 0.2, 0.1, 0, true),
                                    row(2, 0.2, 0.1, 1, false), row(3, 0.2, 0.1, 1, false),
                                    row(4, 0.2, 0.1, 2, true),  row(5, 0.2, 0.1, 1, false),
                                    row(6, 0.2, 0.1, 0, true)};
  const RunSummary s = summariseRun(rows, {});
  EXPECT_EQ(s.watchdog_trips, 2);
  EXPECT_EQ(s.safe_cycles, 4);
  EXPECT_EQ(s.cycles_without_command, 4);
}

TEST(RunRecord, CsvLeavesUnknownsEmptyInsteadOfZeroOrMinusOne) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("tauguard_run_record_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  writeRunCsv(path, {row(0, 0.2, -0.01, 0, true), row(0.001, 0.2, kNaN, 1, false)}, {"j1", "j2"});
  const auto lines = csvLines(path);
  std::filesystem::remove(path);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "t,link_distance,min_distance,n_pairs,a_1,a_2,a_3,r_sec,tau_sec,tau_sec_proj,contacts,"
            "bridge_mode,tau_j1,tau_j2");
  EXPECT_EQ(lines[1], "0.0000,0.2,-0.01,1,0,0,0,1,0,0,0,0,1.5,1.5");  // a penetration, as it is
  EXPECT_EQ(lines[2], "0.0010,0.2,,0,0,0,0,1,0,0,0,1,,");  // no pair, no command: empty fields
}

}  // namespace
}  // namespace tauguard::cli

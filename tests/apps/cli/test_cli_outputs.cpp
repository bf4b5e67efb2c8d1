// The commands' outputs tell the truth (issue 11 §5), as a user runs them: the real tauguard
// binary, its exit codes, its standard output and error, the files it writes.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/tauguard_command.hpp"

namespace {

namespace fs = std::filesystem;

using ::tauguard::test::readFile;

std::string tempPath(const std::string& name) {
  return ::tauguard::test::tempPath("tauguard_cli", name);
}

using ::tauguard::test::CommandResult;

/// Runs `tauguard ARGS` (tests/support/tauguard_command.hpp).
CommandResult tauguard(const std::string& args, const std::string& stdin_line = "") {
  return ::tauguard::test::runTauguard(args, stdin_line);
}

const std::string kJustin = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.urdf";
const std::string kData = std::string(TAUGUARD_SOURCE_DIR) + "/tests/apps/cli/data/";

std::string zeros(int n, const std::string& replace_last = "") {
  std::string s;
  for (int k = 0; k < n; ++k)
    s += std::string(k ? "," : "") + (k == n - 1 && !replace_last.empty() ? replace_last : "0");
  return s;
}

TEST(InspectModelOutputs, NanInQIsAnError) {
  const CommandResult r = tauguard("inspect model " + kJustin + " --q " + zeros(19, "nan"));
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("'nan' is not a finite number"), std::string::npos) << r.err;
  EXPECT_EQ(tauguard("inspect model " + kJustin + " --q " + zeros(19, "inf")).code, 2);
  // A configuration line on standard input too.
  const CommandResult s = tauguard("inspect model " + kJustin + " --q -", zeros(19, "nan"));
  EXPECT_EQ(s.code, 2) << s.out << s.err;
}

TEST(InspectModelOutputs, WrongQCountAndEmptyItemAreUsageErrors) {
  CommandResult r = tauguard("inspect model " + kJustin + " --q 1,2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("expected 19 values"), std::string::npos) << r.err;
  r = tauguard("inspect model " + kJustin + " --q 1,,2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("'' is not a number"), std::string::npos) << r.err;
  EXPECT_EQ(tauguard("inspect model " + kJustin + " --q " + zeros(19)).code, 0);
}

TEST(InspectDistancesOutputs, WrongQCountEmptyItemAndNanAreUsageErrors) {
  CommandResult r = tauguard("inspect distances --robot justin19 --q 1,2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("expected 19 values"), std::string::npos) << r.err;
  r = tauguard("inspect distances --robot justin19 --q " + zeros(18) + ",,0");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("'' is not a number"), std::string::npos) << r.err;
  r = tauguard("inspect distances --robot justin19 --q " + zeros(19, "nan"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(tauguard("inspect distances --robot justin19 --q " + zeros(19)).code, 0);
}

TEST(MonitorOutputs, DurationZeroOrNegativeIsAUsageError) {
  for (const char* d : {"0", "-1"}) {
    const CommandResult r = tauguard(std::string("monitor --duration ") + d);
    EXPECT_EQ(r.code, 2) << d << ": " << r.out << r.err;
    EXPECT_NE(r.err.find("--duration must be > 0"), std::string::npos) << r.err;
  }
}

TEST(BenchOutputs, BadFilterRegexIsAUsageError) {
  const CommandResult r = tauguard("bench --filter '(' --repetitions 1");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("not a regular expression"), std::string::npos) << r.err;
  // A good filter runs its rows, with a time even for one repetition (no aggregates then).
  const CommandResult ok = tauguard(
      "bench --filter 'CollisionQuery/justin_hands/near' --repetitions 1 --min-time 0.01 --json");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const YAML::Node j = YAML::Load(ok.out);
  ASSERT_EQ(j.size(), 1u) << ok.out;
  EXPECT_GT(j[0]["median_ns"].as<double>(), 0.0) << ok.out;
}

/// The summary.json of a demo run, checked for what it must report.
YAML::Node checkSummaryKeys(const std::string& json) {
  const YAML::Node j = YAML::Load(json);
  for (const char* key :
       {"mode", "ok", "cycles", "watched", "closest_pair", "min_watched_distance_m",
        "min_pair_distance_m", "touched_cycles", "watchdog_trips", "bridge_safe_cycles",
        "cycles_without_command", "process_failure", "files"})
    EXPECT_TRUE(j[key].IsDefined()) << key << " missing in\n" << json;
  return j;
}

TEST(DemoOutputs, JsonPrintsOnlyJsonOnStandardOutput) {
  const std::string out = tempPath("demo_inproc");
  const CommandResult r = tauguard("demo --inproc --duration 1.5 --json --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  // The whole of standard output is one JSON object; the status lines went to standard error.
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.front(), '{') << r.out;
  EXPECT_EQ(r.out[r.out.find_last_not_of('\n')], '}') << r.out;
  EXPECT_EQ(r.out.find("t=  1.0 s"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("t=  1.0 s"), std::string::npos) << r.err;
  const YAML::Node j = checkSummaryKeys(r.out);
  EXPECT_EQ(j["watched"].as<std::string>(),
            "left_hand-right_hand");  // the pair exp2.controller.yaml projects
  EXPECT_EQ(j["touched_cycles"].as<long>(), 0);
  EXPECT_EQ(j["watchdog_trips"].as<long>(), 0);
  EXPECT_EQ(j["cycles"].as<long>(), 1500);  // 1.5 s at the bridge's 1 ms period
  // summary.json says the same.
  EXPECT_EQ(YAML::LoadFile(out + "/summary.json")["cycles"].as<long>(), 1500);
  // The plot titles carry the run's own parameters (Exp. #2: d0 0.1 m, z1 0.05 m, z2 0.13 m).
  const std::string gp = readFile(out + "/plots.gp");
  EXPECT_NE(gp.find("d0 = 0.1 m, z1 = 0.05 m, z2 = 0.13 m"), std::string::npos) << gp;
  EXPECT_NE(gp.find("left_hand-right_hand distance"), std::string::npos) << gp;
  fs::remove_all(out);
}

TEST(DemoOutputs, HandsThatTouchMakeTheDemoFail) {
  // A scene whose controller barely repels (F_max 1 mN within 2 mm) and drives the right hand
  // into the left one.
  const std::string out = tempPath("demo_touch");
  const CommandResult r =
      tauguard("demo --inproc --scene " + kData + "touch.yaml --json --out " + out);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const YAML::Node j = checkSummaryKeys(r.out);
  EXPECT_GT(j["touched_cycles"].as<long>(), 0);
  EXPECT_LT(j["min_watched_distance_m"].as<double>(), 0.0);
  // The penetration is in summary.json, not filtered: the smallest pair distance is negative too.
  EXPECT_LT(j["min_pair_distance_m"].as<double>(), 0.0);
  EXPECT_FALSE(j["ok"].as<bool>());
  fs::remove_all(out);
}

TEST(DemoOutputs, ServicesRunReportsWatchdogAndSafeCyclesAndKeepsLogs) {
  // The real processes, for 2 s of scene time.
  const std::string out = tempPath("demo_services");
  const CommandResult r = tauguard("demo --duration 2 --json --out " + out);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node j = checkSummaryKeys(r.out);
  EXPECT_EQ(j["mode"].as<std::string>(), "services");
  EXPECT_GE(j["cycles"].as<long>(), 1900);
  // Every watchdog trip puts the bridge in safe torque for at least one cycle (a loaded machine
  // may trip it: the summary must say so, whatever the count).
  EXPECT_GE(j["bridge_safe_cycles"].as<long>(), j["watchdog_trips"].as<long>());
  EXPECT_EQ(j["process_failure"].as<std::string>(), "");
  EXPECT_TRUE(j["e2e_latency_us"].IsDefined());
  for (const char* log :
       {"sim_bridge.log", "collision_server.log", "controller.log", "monitor.log"})
    EXPECT_TRUE(fs::exists(out + "/" + log)) << log;
  // A cycle without a command has empty torque fields in run.csv, never zeros.
  std::ifstream csv(out + "/run.csv");
  std::string header, line;
  std::getline(csv, header);
  long rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(line.find(",0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0"), std::string::npos)
        << "zero torques written: " << line;
  }
  EXPECT_GE(rows, 1900);
  fs::remove_all(out);
}

TEST(DemoOutputs, LoopCpuRunsTheBridgeAndTheControllerOnItsCpuAndTheOthersElsewhere) {
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof(set), &set), 0);
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  if (cpus.size() < 2) GTEST_SKIP() << "one CPU only: --loop-cpu needs another for the rest";
  const int loop = cpus.back();
  std::string others;  // as the processes log their affinity: "CPUs 0 1"
  for (std::size_t i = 0; i + 1 < cpus.size(); ++i) others += " " + std::to_string(cpus[i]);
  const std::string out = tempPath("demo_loop_cpu");
  const CommandResult r = tauguard("demo --duration 1 --domain 209 --loop-cpu " +
                                   std::to_string(loop) + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* log : {"sim_bridge.log", "controller.log"})
    EXPECT_NE(readFile(out + "/" + log).find("CPUs " + std::to_string(loop) + "\n"),
              std::string::npos)
        << log;
  for (const char* log : {"collision_server.log", "monitor.log"})
    EXPECT_NE(readFile(out + "/" + log).find("CPUs" + others + "\n"), std::string::npos) << log;
  fs::remove_all(out);
}

TEST(SoakOutputs, PrintsProgressEvery10SecondsAndKeepsItsLogs) {
  const std::string logs = tempPath("soak_logs");
  const CommandResult r = tauguard("soak --duration 12 --warmup 2 --domain 97 --logs " + logs);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("  t=  10 s of 12: bridge cycles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("logs kept in " + logs), std::string::npos) << r.out;
  for (const char* log :
       {"sim_bridge.log", "collision_server.log", "controller.log", "monitor.log"})
    EXPECT_TRUE(fs::exists(logs + "/" + log)) << log;
  fs::remove_all(logs);
}

}  // namespace

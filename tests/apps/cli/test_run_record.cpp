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
#include "collision_server/environment_query.hpp"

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

TEST(RunRecord, ObstacleColumnsAndFiguresAreSummarised) {
  std::vector<RunRow> rows = {row(0, 0.2, 0.1, 0, true), row(0.001, 0.2, 0.1, 0, true),
                              row(0.002, 0.2, 0.1, 0, true)};
  rows[0].obstacle_distance = 0.05;
  rows[1].obstacle_distance = -0.001;  // a touch
  rows[1].obstacle_activation = 0.7;
  rows[1].obstacle_pairs = 3;
  // rows[2]: no live obstacle (NaN), not a distance
  const RunSummary s = summariseRun(rows, {}, {"a", "b", "c"});
  EXPECT_DOUBLE_EQ(s.min_obstacle_distance, -0.001);
  EXPECT_EQ(s.closest_obstacle, "b");
  EXPECT_EQ(s.obstacle_touches, 1);
  EXPECT_DOUBLE_EQ(s.max_obstacle_activation, 0.7);
  EXPECT_EQ(s.obstacle_pairs_max, 3);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("tauguard_run_record_obs_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  writeRunCsv(path, rows, {"j1", "j2"}, true);
  const auto lines = csvLines(path);
  std::filesystem::remove(path);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[0].find(",tau_j2,obstacle_distance,obstacle_activation,obstacle_pairs"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[2].find(",1.5,-0.001,0.7,3"), std::string::npos) << lines[2];
  EXPECT_NE(lines[3].find(",1.5,,0,0"), std::string::npos) << lines[3];  // no obstacle: empty
}

collision::ObstacleSet sphereSet(const char* source, double x, double vx, double lifetime) {
  collision::ObstacleSet set;
  std::snprintf(set.source.data(), set.source.size(), "%s", source);
  set.source_id = collision::sourceId(source);
  set.lifetime_s = lifetime;
  set.n = 1;
  set.obstacles[0].id = 7;
  set.obstacles[0].radius = 0.1;
  set.obstacles[0].oMo.p = Eigen::Vector3d(x, 0, 1);
  set.obstacles[0].v = Eigen::Vector3d(vx, 0, 0);
  return set;
}

TEST(RunRecord, ObstacleTimelineHoldsTheNewestSetReceivedAndMovesItOn) {
  ObstacleTimeline tl;
  tl.add(1'000'000'000, sphereSet("a", 0.0, 1.0, 0.1));  // received at 1 s, x = 0, 1 m/s
  tl.add(1'050'000'000, sphereSet("a", 0.5, 0.0, 0.1));  // at 1.05 s, resting at x = 0.5
  tl.add(1'020'000'000, sphereSet("b", 2.0, 0.0, 0.01));
  std::vector<LiveObstacle> live;
  tl.at(999'999'999, live);  // before any set
  EXPECT_TRUE(live.empty());
  tl.at(1'010'000'000, live);  // a's first set, 10 ms on at 1 m/s
  ASSERT_EQ(live.size(), 1u);
  EXPECT_EQ(live[0].name, "a/7");
  EXPECT_NEAR(live[0].obstacle.oMo.p.x(), 0.01, 1e-12);
  tl.at(1'025'000'000, live);  // a's first set (25 mm on) and b's (5 ms old, alive)
  ASSERT_EQ(live.size(), 2u);
  EXPECT_NEAR(live[0].obstacle.oMo.p.x(), 0.025, 1e-12);
  EXPECT_EQ(live[1].name, "b/7");
  tl.at(1'050'000'000, live);  // a's second set at its receipt; b's expired (30 ms > 10 ms)
  ASSERT_EQ(live.size(), 1u);
  EXPECT_NEAR(live[0].obstacle.oMo.p.x(), 0.5, 1e-12);
  tl.at(1'200'000'000, live);  // a's last set is 150 ms old: expired (lifetime 0.1 s)
  EXPECT_TRUE(live.empty());
  EXPECT_EQ(tl.sets(), 3u);
}

TEST(RunRecord, ObstacleDistanceIsTheCollisionServersSmallestEnvironmentPair) {
  // justin19 at its home posture, a sphere near the right hand: the brute force over every
  // environment volume equals the collision server's culled query (its most critical pair).
  const collision::RobotSetup setup = collision::loadRobot(
      std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.collision.yaml");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(setup.model.nv);
  const double home[] = {0,    0,    0,    -0.60, 1.40,  -0.65, 1.55,  0.85, -0.95, 0.25,
                         0.60, 1.40, 0.65, 1.55,  -0.85, -0.95, -0.25, 0,    0};
  ASSERT_EQ(setup.model.nv, 19);
  for (int k = 0; k < 19; ++k) q[k] = home[k];
  ObstacleDistance brute(setup);
  collision::CollisionData data(setup.model, setup.collision);
  collision::EnvironmentData env(setup.collision);
  for (const double z : {1.30, 1.25, 1.20, 1.15}) {  // approaching the hand, into it at the end
    collision::ObstacleSet set = sphereSet("s", 0.65, 0.0, 1.0);
    set.obstacles[0].oMo.p = Eigen::Vector3d(0.65, -0.126, z);
    collision::ObstacleWorld world;
    ASSERT_EQ(world.update(set, 0), collision::ObstacleWorld::Update::Taken);
    collision::computeDistances(setup.model, setup.collision, data, q);
    const collision::EnvironmentReport& r =
        collision::computeEnvironmentDistances(setup.collision, data, world, env);
    const LiveObstacle live[] = {{set.obstacles[0], "s/7"}};
    const double d = brute(q, live);
    ASSERT_GT(r.num_pairs, 0) << "z " << z;
    EXPECT_NEAR(d, r.pairs[0].distance, 1e-12) << "z " << z;
    EXPECT_NE(brute.closest().find(" - s/7"), std::string::npos) << brute.closest();
  }
  EXPECT_TRUE(std::isinf(brute(q, {})));
}

}  // namespace
}  // namespace tauguard::cli

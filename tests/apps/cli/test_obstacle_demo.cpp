// The obstacle demo (issue 14 §5) as a user runs it: `tauguard demo --scene obstacle` starts
// the real processes and the scripted obstacle source on this test's DDS domain; the summary's
// obstacle figures (the distance computed by the demo from the recorded states and obstacle
// sets, the activation from the controller's status) say the arm yielded, never touched the
// sphere and recovered its task. The monitor's obstacle rows are checked against a real source.
// DDS domains 190-193 (this test's own).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/process.hpp"

#include "tests/support/tauguard_command.hpp"

namespace {

namespace fs = std::filesystem;

using ::tauguard::test::readFile;

std::string tempPath(const std::string& name) {
  return ::tauguard::test::tempPath("tauguard_obsdemo", name);
}

using ::tauguard::test::CommandResult;

/// Runs `tauguard ARGS` (tests/support/tauguard_command.hpp).
CommandResult tauguard(const std::string& args) {
  return ::tauguard::test::runTauguard(args);
}

const std::string kScenes = std::string(TAUGUARD_SOURCE_DIR) + "/config/scenes/";
const std::string kData = std::string(TAUGUARD_SOURCE_DIR) + "/tests/apps/cli/data/";

/// A private credentials folder for the secured demo (never the user's home), removed at the end.
class PrivateSecurityHome : public ::testing::Environment {
 public:
  void SetUp() override {
    dir_ = tempPath("security");
    ::setenv("TAUGUARD_SECURITY_HOME", dir_.c_str(), 1);
    ::unsetenv("TAUGUARD_SECURITY_DIR");
  }
  void TearDown() override {
    fs::remove_all(dir_);
    // ensureCredentials' lock file beside the folder (apps/launch/security_setup.cpp): nobody
    // else uses this folder, so it can go too.
    const fs::path folder(dir_);
    std::error_code ec;
    fs::remove(folder.parent_path() / ("." + folder.filename().string() + ".lock"), ec);
  }

 private:
  std::string dir_;
};
const auto* const kSecurityHome =
    ::testing::AddGlobalTestEnvironment(new PrivateSecurityHome);  // NOLINT

TEST(ObstacleDemo, TheArmYieldsToTheSphereNeverTouchesItAndRecovers) {
  // The sphere rests 1 s, passes through the right arm's workspace (0.8 m at 0.3 m/s) and comes
  // back by 6.3 s of the source's clock; 9 s of scene time cover the pass, the return and the
  // recovery.
  const std::string out = tempPath("demo");
  const auto t0 = std::chrono::steady_clock::now();
  const CommandResult r =
      tauguard("demo --scene obstacle --duration 9 --domain 190 --json --out " + out);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The wall time is a figure, not an assertion (about 20 s on an idle 2-core machine: 9 s of
  // scene time, start-up with DDS Security and the stop).
  std::printf("obstacle demo: %.1f s wall time\n%s\n", wall, r.out.c_str());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node j = YAML::LoadFile(out + "/summary.json");
  EXPECT_TRUE(j["ok"].as<bool>());
  EXPECT_EQ(j["mode"].as<std::string>(), "services");
  EXPECT_EQ(j["process_failure"].as<std::string>(), "");
  EXPECT_GE(j["cycles"].as<long>(), 8900);
  // Never touched: the obstacle (distance from the recorded states and sets) nor itself.
  const double d_min = j["min_obstacle_distance_m"].as<double>();
  EXPECT_GT(d_min, 0.0);
  EXPECT_EQ(j["obstacle_touched_cycles"].as<long>(), 0);
  EXPECT_EQ(j["touched_cycles"].as<long>(), 0);
  EXPECT_GT(j["min_watched_distance_m"].as<double>(), 0.0);
  // null when the controller never had a contact report (its handshake with the collision
  // server stalled: docs/security.md, Limits): a failure that says so, not a conversion error.
  ASSERT_FALSE(j["min_pair_distance_m"].IsNull())
      << "the controller never had a contact report: cycles_without_contacts "
      << j["cycles_without_contacts"].as<long>() << " of " << j["cycles"].as<long>()
      << " (controller.log: 'without a report')";
  EXPECT_GT(j["min_pair_distance_m"].as<double>(), 0.0);
  // The sphere acted: it came within the environment class's z2 (0.13 m) of the arm, the
  // controller used environment pairs and their activation rose clearly.
  EXPECT_LT(d_min, 0.13);
  EXPECT_GE(j["obstacle_pairs_max"].as<long>(), 1);
  EXPECT_GT(j["max_obstacle_activation"].as<double>(), 0.3);
  // The arm yielded (the TCP was pushed off its target) and the task recovered after the pass.
  const double max_err = j["task"]["max_position_error_m"].as<double>();
  const double final_err = j["task"]["final_position_error_m"].as<double>();
  EXPECT_GT(max_err, 0.02);
  EXPECT_LT(final_err, 0.005);
  EXPECT_LT(final_err, 0.2 * max_err);
  // The source ran as its own process, its log kept; the plots include the obstacle's.
  EXPECT_TRUE(fs::exists(out + "/obstacles.log"));
  bool have_png = false;
  for (const auto& f : j["files"]) have_png |= f.as<std::string>() == "obstacle.png";
  EXPECT_TRUE(have_png) << "obstacle.png not in files (gnuplot missing?)";
  // run.csv carries the obstacle columns.
  std::ifstream csv(out + "/run.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("obstacle_distance,obstacle_activation,obstacle_pairs"), std::string::npos)
      << header;
  // The monitor (its --json lines in monitor.log) showed the source and the environment pairs:
  // the collision server's reports with environment pairs, counted over every contact_pairs the
  // monitor received (pairs_reported is only the newest at each line). The demo started the
  // bridge once the monitor saw the collision server and the controller (its --ready-file).
  bool monitor_source = false, monitor_pairs = false;
  std::ifstream mon(out + "/monitor.log");
  for (std::string line; std::getline(mon, line);) {
    if (line.empty() || line.front() != '{') continue;
    const YAML::Node m = YAML::Load(line);
    for (const auto& s : m["obstacle_sources"])
      monitor_source |= s["source"].as<std::string>() == "scripted" &&
                        s["obstacles"].as<int>() == 2 && !s["silent"].as<bool>();
    const YAML::Node env = m["environment"];
    if (env["pairs_reported_max"].IsScalar() && !env["pairs_reported_max"].IsNull())
      monitor_pairs |=
          env["pairs_reported_max"].as<int>() >= 1 && env["reports_with_pairs"].as<long>() >= 1;
  }
  EXPECT_TRUE(monitor_source) << "monitor.log:\n" << readFile(out + "/monitor.log");
  EXPECT_TRUE(monitor_pairs) << "monitor.log:\n" << readFile(out + "/monitor.log");
  if (::testing::Test::HasFailure())
    std::printf("obstacle demo: output kept in %s\n", out.c_str());
  else
    fs::remove_all(out);
}

TEST(ObstacleDemo, InProcessTheSameSceneRunsAndATouchFailsTheDemo) {
  // In process (sim time): the obstacle scene runs, the figures are there.
  const std::string out = tempPath("inproc");
  const CommandResult r =
      tauguard("demo --inproc --scene obstacle --duration 7 --json --out " + out);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node j = YAML::Load(r.out);
  EXPECT_EQ(j["mode"].as<std::string>(), "inproc");
  EXPECT_GT(j["min_obstacle_distance_m"].as<double>(), 0.0);
  EXPECT_GE(j["obstacle_pairs_max"].as<long>(), 1);
  EXPECT_GT(j["max_obstacle_activation"].as<double>(), 0.3);
  fs::remove_all(out);
  // A controller that barely repels obstacles: the sphere runs into the arm, the demo fails.
  const std::string touch = tempPath("inproc_touch");
  const CommandResult t = tauguard("demo --inproc --scene " + kData +
                                   "obstacle_touch.yaml --duration 5 --json --out " + touch);
  EXPECT_EQ(t.code, 1) << t.out << t.err;
  const YAML::Node k = YAML::Load(t.out);
  EXPECT_FALSE(k["ok"].as<bool>());
  EXPECT_LE(k["min_obstacle_distance_m"].as<double>(), 0.0);
  EXPECT_GT(k["obstacle_touched_cycles"].as<long>(), 0);
  fs::remove_all(touch);
}

TEST(ObstacleDemo, ASceneWithoutObstaclesHasNullObstacleFigures) {
  const std::string out = tempPath("inproc_exp2");
  const CommandResult r = tauguard("demo --inproc --scene exp2 --duration 0.5 --json --out " + out);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node j = YAML::Load(r.out);
  for (const char* k : {"min_obstacle_distance_m", "max_obstacle_activation", "obstacle_pairs_max",
                        "obstacle_touched_cycles", "closest_obstacle_pair"}) {
    ASSERT_TRUE(j[k].IsDefined()) << k;
    EXPECT_TRUE(j[k].IsNull()) << k;
  }
  // run.csv as before: no obstacle columns.
  std::ifstream csv(out + "/run.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.find("obstacle"), std::string::npos) << header;
  fs::remove_all(out);
}

TEST(ObstacleDemo, SceneNamesResolveAndAnUnknownOneListsTheScenes) {
  const CommandResult r = tauguard("demo --inproc --scene nosuch --duration 0.1");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--scene nosuch: no scene of that name"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exp2, obstacle, panda, soak, yumi"), std::string::npos) << r.err;
  const CommandResult h = tauguard("demo --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("config/scenes/NAME.yaml"), std::string::npos) << h.out;
}

TEST(ObstacleDemo, ABadObstacleFileIsRefusedNamingFileAndField) {
  // The scene names a missing file: loadScene's error (scene file, line, field).
  CommandResult r = tauguard("demo --inproc --scene " + kData + "obstacle_missing.yaml");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("obstacle_missing.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("obstacles"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  // The file exists but is wrong: the obstacle scene's own error (its file, line, field).
  r = tauguard("demo --scene " + kData + "obstacle_bad.yaml --domain 192 --insecure");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("bad.obstacles.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("speed"), std::string::npos) << r.err;
  // tauguard validate says the same of the scene and of the obstacle file alone.
  r = tauguard("validate " + kData + "obstacle_bad.yaml");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("bad.obstacles.yaml:"), std::string::npos) << r.out << r.err;
  r = tauguard("validate " + kData + "bad.obstacles.yaml");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("speed"), std::string::npos) << r.out << r.err;
  r = tauguard("validate " + kScenes + "obstacle.yaml");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

/// Lines of a growing log file, read as they come.
class LogLines {
 public:
  explicit LogLines(std::string path) : path_(std::move(path)) {}
  /// The next complete line, waiting up to \p timeout for it.
  bool next(std::string& line, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      std::ifstream in(path_);
      in.seekg(static_cast<std::streamoff>(offset_));
      std::string l;
      if (std::getline(in, l) && !in.eof()) {
        offset_ += l.size() + 1;
        line = l;
        return true;
      }
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // polls the file
    }
  }

 private:
  std::string path_;
  std::size_t offset_ = 0;
};

TEST(ObstacleMonitor, ShowsASourceItsAgeAndCountAndFlagsItSilentWhenItStops) {
  namespace tn = tauguard::node;
  const std::string bin = TAUGUARD_BINARY_DIR;
  const std::string log = tempPath("monitor.log"), src_log = tempPath("source.log");
  const std::string scene = tempPath("mon.obstacles.yaml");
  std::ofstream(scene) << "source: montest\nrate_hz: 50\nlifetime_s: 0.2\nobstacles:\n"
                          "  - {id: 1, shape: sphere, radius: 0.1, position: [2, 0, 1]}\n"
                          "  - {id: 2, shape: capsule, radius: 0.05, half_length: 0.2, "
                          "position: [2, 1, 1]}\n"
                          "  - {id: 3, shape: sphere, radius: 0.05, position: [2, 2, 1]}\n";
  const std::string table_log = tempPath("monitor_table.log");
  tn::ChildProcess monitor =
      tn::spawnProcess("monitor", {bin + "/tauguard_monitor", "--json", "--domain", "191"}, log);
  tn::ChildProcess table =
      tn::spawnProcess("monitor", {bin + "/tauguard_monitor", "--domain", "191"}, table_log);
  LogLines lines(log), table_lines(table_log);
  std::string line;
  // The monitors run (their first lines), then the source for 2 s.
  ASSERT_TRUE(lines.next(line, std::chrono::seconds(30))) << readFile(log);
  ASSERT_TRUE(table_lines.next(line, std::chrono::seconds(30))) << readFile(table_log);
  tn::ChildProcess source = tn::spawnProcess(
      "obstacles",
      {bin + "/tauguard_obstacles", "--scene", scene, "--duration", "2", "--domain", "191"},
      src_log);
  bool live = false, silent = false;
  for (int k = 0; k < 30 && !(live && silent); ++k) {
    if (!lines.next(line, std::chrono::seconds(5))) break;
    if (line.empty() || line.front() != '{') continue;
    const YAML::Node m = YAML::Load(line);
    for (const auto& s : m["obstacle_sources"]) {
      if (s["source"].as<std::string>() != "montest") continue;
      EXPECT_EQ(s["obstacles"].as<int>(), 3) << line;
      EXPECT_DOUBLE_EQ(s["lifetime_s"].as<double>(), 0.2) << line;
      const double age = s["age_s"].as<double>();
      // silent exactly when the last set is older than its lifetime
      EXPECT_EQ(s["silent"].as<bool>(), age > 0.2) << line;
      if (!s["silent"].as<bool>()) live = true;
      if (live && s["silent"].as<bool>()) silent = true;
    }
    // No collision server on this domain: the environment row is there, null.
    EXPECT_TRUE(m["environment"]["pairs_reported"].IsNull()) << line;
    EXPECT_TRUE(m["environment"]["pairs_reported_max"].IsNull()) << line;
  }
  EXPECT_TRUE(live) << "the monitor never showed the live source:\n" << readFile(log);
  EXPECT_TRUE(silent) << "the monitor never flagged the stopped source silent:\n" << readFile(log);
  // The table: the source's row, then SILENT.
  bool table_row = false, table_silent = false;
  while (!table_silent && table_lines.next(line, std::chrono::seconds(10))) {
    if (line.find("obstacle source montest") == std::string::npos) continue;
    table_row |= line.find("3 obstacles") != std::string::npos;
    table_silent =
        line.find("SILENT: its last set is older than its lifetime (0.200 s)") != std::string::npos;
  }
  EXPECT_TRUE(table_row) << readFile(table_log);
  EXPECT_TRUE(table_silent) << readFile(table_log);
  EXPECT_EQ(tn::stopProcess(table, SIGINT, std::chrono::seconds(10)), 0) << readFile(table_log);
  fs::remove(table_log);
  EXPECT_TRUE(tn::waitProcess(source, std::chrono::seconds(10)));
  EXPECT_EQ(source.exit_code, 0) << readFile(src_log);
  EXPECT_EQ(tn::stopProcess(monitor, SIGINT, std::chrono::seconds(10)), 0) << readFile(log);
  fs::remove(log);
  fs::remove(src_log);
  fs::remove(scene);
}

TEST(ObstacleSource, OnTheSimulationClockItsObstaclesMoveWithTheStatesSeqNotTheWallClock) {
  // `tauguard obstacles --sim-clock 0.001` against states this test publishes as the bridge
  // (participant sim_bridge: the legitimate writer), 10 ms of simulation time apart each as soon
  // as the set of the one before arrived (far faster than the wall clock): a sphere
  // moving along x at 1 m/s from t = 0 is at x = seq x 0.001 in the set of each state, a set
  // every 10 ms of simulation time (rate_hz 100).
  namespace tn = tauguard::node;
  namespace msg = tauguard::msg;
  const std::string bin = TAUGUARD_BINARY_DIR;
  const std::string scene = tempPath("simclock.obstacles.yaml"), src_log = tempPath("simclock.log");
  std::ofstream(scene) << "source: simclock\nrate_hz: 100\nlifetime_s: 0.5\nobstacles:\n"
                          "  - {id: 1, shape: sphere, radius: 0.1, waypoints: {points: [[0, 0, "
                          "1], [10, 0, 1]], speed: 1.0, mode: stop}}\n";
  tauguard::dds::DdsOptions o;
  o.domain_id = 193;
  o.profiles_file = std::string(TAUGUARD_SOURCE_DIR) + "/config/dds_profiles.xml";
  tauguard::dds::Participant participant(o, "sim_bridge");
  // The bridge's states as the source reads them: in the deferred partition (docs/dds.md).
  tauguard::dds::Writer<msg::JointState, msg::JointStatePubSubType> states(
      participant, "joint_state", "", tauguard::dds::Partition::Deferred);
  tauguard::dds::Reader<msg::ObstacleSet, msg::ObstacleSetPubSubType> sets(participant,
                                                                           "obstacles");
  tn::ChildProcess source = tn::spawnProcess(
      "obstacles",
      {bin + "/tauguard_obstacles", "--scene", scene, "--sim-clock", "0.001", "--domain", "193"},
      src_log);
  ASSERT_TRUE(states.waitForMatched(1, std::chrono::seconds(30))) << readFile(src_log);
  ASSERT_TRUE(sets.waitForMatched(1, std::chrono::seconds(30))) << readFile(src_log);
  msg::JointState js;
  js.n(19);
  js.header().bridge_id(42);
  msg::ObstacleSet set;
  // State seq until its set arrives (joint_state is best effort: the state again), at most
  // \p attempts times 100 ms; the x of the sphere in that set. A set of an earlier state still
  // on its way (x below this state's: seen once on the loaded machine) is not this state's.
  auto exchange = [&](std::uint64_t seq, int attempts, double& x, double earlier_than = -1) {
    js.header().seq(seq);
    js.header().stamp_ns(tn::monotonicNs());
    bool got = false;
    for (int attempt = 0; attempt < attempts && !got; ++attempt) {
      states.write(js);
      sets.waitForData(std::chrono::milliseconds(100));
      while (sets.take(set)) {
        const double xs = set.obstacles()[0].position()[0];
        if (xs < earlier_than) continue;
        got = true;
        x = xs;
      }
    }
    return got;
  };
  // Discovery: the source publishes one set per 10 ms of simulation time, on a volatile topic,
  // so a set written before its writer has matched this reader (the two sides match at
  // different moments) is gone for good. States 10 ms apart until the first set arrives (it
  // failed once in CI at state 0, 10 s of the same state and no set); then 20 more.
  std::uint64_t seq = 0;
  double x = -1;
  bool started = false;
  for (int tries = 0; tries < 60 && !started; ++tries, seq += 10) started = exchange(seq, 5, x);
  ASSERT_TRUE(started) << "no set for any state up to " << seq << "\n" << readFile(src_log);
  // A set of an earlier state still on its way would be taken for the next state's: 300 ms of
  // quiet first.
  for (const auto quiet = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
       std::chrono::steady_clock::now() < quiet;) {
    sets.waitForData(std::chrono::milliseconds(50));
    while (sets.take(set)) {
    }
  }
  for (const std::uint64_t end = seq + 200; seq <= end; seq += 10) {
    const double previous = static_cast<double>(seq - 10) * 0.001 + 1e-9;
    ASSERT_TRUE(exchange(seq, 100, x, previous)) << "no set for state " << seq << "\n"
                                                 << readFile(src_log);
    EXPECT_NEAR(x, static_cast<double>(seq) * 0.001, 1e-12) << "state " << seq;
    EXPECT_STREQ(set.source().data(), "simclock");
  }
  EXPECT_EQ(tn::stopProcess(source, SIGINT, std::chrono::seconds(10)), 0) << readFile(src_log);
  fs::remove(scene);
  fs::remove(src_log);
}

}  // namespace

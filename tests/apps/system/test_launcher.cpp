// The launcher itself (apps/launch/launcher.hpp), with plain shell processes standing in for
// the services: a process that dies is named with its exit code and the end of its log, the
// driver's end ends the run, everything is stopped in reverse order, the logs stay, a missing
// program and a failed discovery are errors. (The real processes: test_pipeline and the
// other multi-process tests, which start everything through it.)
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "apps/launch/launcher.hpp"
#include "apps/launch/system_recorder.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/dds/endpoints.hpp"

namespace tauguard::launch {
namespace {

namespace fs = std::filesystem;
constexpr int kDomain = 218;

/// A shell process (no DDS, no latency_report).
ProcessSpec shell(const std::string& name, const std::string& script) {
  ProcessSpec s = silent(service(name, {"-c", script}));
  s.program = "/bin/sh";
  s.dds = false;
  return s;
}

/// A shell service that ends with code 0 on SIGINT, as the tauguard processes do; it writes
/// "<name> stopped" to \p order when it does.
ProcessSpec stoppable(const std::string& name, const std::string& order) {
  return shell(name, "trap 'echo " + name + " stopped >> " + order + "; exit 0' INT; echo " + name +
                         " up; while :; do sleep 0.05; done");
}

class LauncherTest : public ::testing::Test {
 protected:
  LauncherTest()
      : participant_(options(), "test_launcher"), recorder_(participant_, 19, streams()) {
    logs_ = (fs::temp_directory_path() / ("tauguard-test-launcher-" + std::to_string(::getpid())))
                .string();
    fs::remove_all(logs_);
  }
  ~LauncherTest() override { fs::remove_all(logs_); }
  static dds::DdsOptions options() {
    dds::DdsOptions o;
    o.domain_id = kDomain;
    o.profiles_file = std::string(TAUGUARD_SOURCE_DIR) + "/config/dds_profiles.xml";
    return o;
  }
  static node::RecordedStreams streams() {
    node::RecordedStreams s;
    s.joint_state = s.torque_command = false;
    return s;
  }
  SystemOptions system() const {
    SystemOptions o;
    o.domain = kDomain;
    o.log_dir = logs_;
    o.stop_timeout = std::chrono::seconds(5);
    return o;
  }
  dds::Participant participant_;
  node::SystemRecorder recorder_;
  std::string logs_;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(LauncherTest, AProcessThatDiesIsNamedWithItsCodeAndTheEndOfItsLog) {
  Launcher l(system());
  RunPlan plan;
  const std::string order = logs_ + "/order.txt";
  plan.services = {stoppable("first", order),
                   shell("collision_server",
                         "echo loading; echo 'cannot open robot.urdf' >&2; sleep 0.3; exit 3")};
  plan.driver = stoppable("bridge", order);
  plan.max_wall_s = 30;
  const RunOutcome out = runSystem(l, recorder_, plan);
  EXPECT_FALSE(out.ok());
  ASSERT_EQ(out.end, RunOutcome::End::ProcessDied) << out.describe();
  ASSERT_TRUE(out.died);
  EXPECT_EQ(out.died->name, "collision_server");
  EXPECT_EQ(out.died->code, 3);
  EXPECT_NE(out.died->tail.find("cannot open robot.urdf"), std::string::npos) << out.died->tail;
  const std::string text = out.describe();
  EXPECT_NE(text.find("collision_server exited with code 3"), std::string::npos) << text;
  EXPECT_NE(text.find(logs_ + "/collision_server.log"), std::string::npos) << text;
  // The others were stopped, in reverse order, and every log is kept.
  EXPECT_EQ(readFile(order), "bridge stopped\nfirst stopped\n");
  for (const char* log : {"first.log", "collision_server.log", "bridge.log"})
    EXPECT_TRUE(fs::exists(logs_ + "/" + log)) << log;
}

TEST_F(LauncherTest, TheDriversEndEndsTheRunAndTheServicesStopInReverseOrder) {
  Launcher l(system());
  RunPlan plan;
  const std::string order = logs_ + "/order.txt";
  plan.services = {stoppable("a", order), stoppable("b", order)};
  plan.driver = shell("bridge", "sleep 0.5; echo ran its steps");
  plan.max_wall_s = 30;
  int ticks = 0;
  plan.tick = std::chrono::milliseconds(100);
  const RunOutcome out = runSystem(l, recorder_, plan, [&] { ++ticks; });
  EXPECT_TRUE(out.ok()) << out.describe();
  EXPECT_EQ(out.end, RunOutcome::End::DriverFinished);
  EXPECT_EQ(out.driver_code, 0);
  EXPECT_GE(ticks, 3);  // about 5 in 0.5 s
  EXPECT_EQ(readFile(order), "b stopped\na stopped\n");
  EXPECT_NE(readFile(logs_ + "/bridge.log").find("ran its steps"), std::string::npos);
}

TEST_F(LauncherTest, ADriverThatFailsIsAProcessDeath) {
  Launcher l(system());
  RunPlan plan;
  plan.driver = shell("bridge", "echo 'state 12: stale command' >&2; exit 1");
  const RunOutcome out = runSystem(l, recorder_, plan);
  EXPECT_FALSE(out.ok());
  ASSERT_EQ(out.end, RunOutcome::End::ProcessDied) << out.describe();
  EXPECT_EQ(out.died->name, "bridge");
  EXPECT_NE(out.died->tail.find("stale command"), std::string::npos);
}

// The wall limit counts from the driver's first recorded state, not from its start: a real
// bridge that waits for a subscriber appearing only after the whole limit (as a bridge does
// whose handshakes stall and are recovered, 30 s each) still runs its steps. (The obstacle
// demo failed so once: two stall recoveries of the bridge took 60 s of its 69.)
TEST_F(LauncherTest, TheWallLimitCountsFromTheDriversFirstState) {
  SystemOptions o = system();
  o.bin_dir = TAUGUARD_BINARY_DIR;
  Launcher l(o);
  node::SystemRecorder states(participant_, 19);  // records joint_state
  RunPlan plan;
  plan.driver = service(
      "sim_bridge", {"--robot", std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.urdf",
                     "--steps", "100", "--wait-subscribers", "2"});
  plan.max_wall_s = 10.0;
  plan.discovery_timeout = std::chrono::seconds(60);
  // The bridge's second joint_state subscriber, 12 s after the start: after the wall limit.
  std::unique_ptr<dds::Reader<msg::JointState, msg::JointStatePubSubType>> late;
  std::thread subscriber([&] {
    std::this_thread::sleep_for(std::chrono::seconds(12));
    late = std::make_unique<dds::Reader<msg::JointState, msg::JointStatePubSubType>>(participant_,
                                                                                     "joint_state");
  });
  RunOutcome out;
  try {
    out = runSystem(l, states, plan);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
  }
  subscriber.join();
  EXPECT_TRUE(out.ok()) << out.describe() << "\n" << readFile(logs_ + "/sim_bridge.log");
  EXPECT_EQ(out.end, RunOutcome::End::DriverFinished) << out.describe();
  EXPECT_GT(out.wall_s, 12.0) << "the bridge started before its second subscriber";
  EXPECT_NE(readFile(logs_ + "/sim_bridge.log").find("stopped after 100 cycles"), std::string::npos)
      << readFile(logs_ + "/sim_bridge.log");
}

TEST_F(LauncherTest, TheDurationEndsARunWhoseDriverWouldNot) {
  Launcher l(system());
  RunPlan plan;
  plan.driver = stoppable("bridge", logs_ + "/order.txt");
  plan.duration_s = 0.3;
  const RunOutcome out = runSystem(l, recorder_, plan);
  EXPECT_TRUE(out.ok()) << out.describe();
  EXPECT_EQ(out.end, RunOutcome::End::DurationReached);
  EXPECT_LT(out.wall_s, 5.0);
}

TEST_F(LauncherTest, UndiscoveredServicesAreADiscoveryFailureNotASleep) {
  // A "service" that claims to publish latency_report but never joins the domain.
  Launcher l(system());
  RunPlan plan;
  ProcessSpec mute = shell("controller", "while :; do sleep 0.05; done");
  mute.reports_latency = true;
  plan.services = {mute};
  plan.driver = shell("bridge", "exit 0");
  plan.discovery_timeout = std::chrono::milliseconds(700);
  const RunOutcome out = runSystem(l, recorder_, plan);
  EXPECT_FALSE(out.ok());
  EXPECT_EQ(out.end, RunOutcome::End::DiscoveryFailed) << out.describe();
  EXPECT_FALSE(fs::exists(logs_ + "/bridge.log"))
      << "the driver must not start before the services are discovered";
}

TEST_F(LauncherTest, AMissingProgramIsAnErrorNamingIt) {
  SystemOptions o = system();
  o.bin_dir = "/nonexistent/bin";
  Launcher l(o);
  try {
    l.start(service("controller", {}));
    FAIL() << "started a missing program";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/bin/tauguard_controller not found"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(LauncherTest, APrefixGoesInFrontOfTheCommandLine) {
  SystemOptions o = system();
  o.prefixes["wrapped"] = {"/usr/bin/env", "TAUGUARD_TEST_PREFIX=seen"};
  Launcher l(o);
  const std::size_t i = l.start(shell("wrapped", "echo prefix $TAUGUARD_TEST_PREFIX"));
  ASSERT_TRUE(l.waitExit(i, std::chrono::seconds(10)));
  EXPECT_EQ(l.child(i).exit_code, 0);
  EXPECT_NE(readFile(l.logPath(i)).find("prefix seen"), std::string::npos)
      << readFile(l.logPath(i));
}

}  // namespace
}  // namespace tauguard::launch

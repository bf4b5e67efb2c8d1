// Processes that disagree refuse to run (issue 11 §4, services/node/identity.hpp): the real
// executables on DDS domains 226, 227 and 229, each mismatch fed for real, in lockstep and in
// real time. The refusing process exits 1 with a line naming both values; the monitor shows it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "system_harness.hpp"

namespace tauguard::test {
namespace {

const std::string kScene = source("tests/apps/system/data/reach.yaml");
const std::string kJustin = source("config/robots/justin19.urdf");
const std::string kHands = source("config/robots/justin_hands.urdf");


/// The monitor's JSON lines that list at least one mismatch containing every one of \p words.
bool monitorShows(const std::string& log, const std::vector<std::string>& words) {
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find("\"mismatches\":[\"");
    if (at == std::string::npos) continue;
    bool all = true;
    for (const auto& w : words) all = all && line.find(w, at) != std::string::npos;
    if (all) return true;
  }
  return false;
}

// The controller loads the collision model the reports are of (issue 12 §1), so a reach beyond
// the reports is refused before the controller joins the domain: at start-up, by the report reach
// check (docs/collision.md "Report reach"), a ConfigError naming the collision model's file, the
// field reporting.margin and both distances. It never publishes (the monitor cannot list it: the
// start-up exchange's reach check stays for a controller given another model, which the collision
// identity check then refuses too).
TEST(Mismatch, AControllerReachingFartherThanTheReportsRefusesInLockstep) {
  System sys(226);
  Recorder rec(sys.domain());
  sys.start("collision_server", {"--robot", "justin19"});
  const auto controller = sys.start(
      "controller", {"--robot", kJustin, "--scene", kScene, "--config",
                     source("tests/apps/system/data/far_reach.controller.yaml"), "--lockstep"});
  sys.start("sim_bridge",
            {"--robot", kJustin, "--q0", homePosture(), "--lockstep", "--steps", "100000"});
  ASSERT_TRUE(sys.waitExit(controller, std::chrono::seconds(60)))
      << "the controller ran on with a reach beyond the reports";
  EXPECT_EQ(sys.child(controller).exit_code, 1);
  const std::string log = sys.log("controller");
  EXPECT_NE(log.find("justin19.collision.yaml: reporting.margin"), std::string::npos) << log;
  EXPECT_NE(log.find("0.200000 m"), std::string::npos)
      << "the controller's reach is named: " << log;
  EXPECT_NE(log.find("0.190000 m"), std::string::npos)
      << "the model's reporting distance is named: " << log;
  EXPECT_TRUE(rec.commands().empty()) << "a command was sent before the refusal";
}

TEST(Mismatch, ACollisionServerOfTheDefaultRobotBesideABridgeOfAnotherRefuses) {
  System sys(227);
  const auto monitor = sys.start("monitor", {"--json", "--duration", "5"});
  sys.start("sim_bridge", {"--robot", kHands, "--steps", "100000"});
  const auto server = sys.start("collision_server", {});  // no --robot: justin19
  ASSERT_TRUE(sys.waitExit(server, std::chrono::seconds(60)))
      << "the collision server ran on beside a bridge of another robot";
  EXPECT_EQ(sys.child(server).exit_code, 1);
  const std::string log = sys.log("collision_server");
  EXPECT_NE(log.find("refusing to run"), std::string::npos) << log;
  EXPECT_NE(log.find("'justin_hands' ("), std::string::npos)
      << "the bridge's robot is named: " << log;
  EXPECT_NE(log.find("'justin19' (19 joints"), std::string::npos)
      << "the collision model's robot is named: " << log;
  ASSERT_TRUE(sys.waitExit(monitor, std::chrono::seconds(60)));
  EXPECT_TRUE(monitorShows(sys.log("monitor"), {"justin_hands", "justin19"}))
      << sys.log("monitor");
}

TEST(Mismatch, AControllerOfAnotherRobotThanTheBridgesRefusesInRealTime) {
  System sys(229);
  const auto controller = sys.start("controller", {"--robot", kHands});
  sys.start("sim_bridge", {"--robot", kJustin, "--q0", homePosture(), "--steps", "100000"});
  ASSERT_TRUE(sys.waitExit(controller, std::chrono::seconds(60)))
      << "the controller ran on beside a bridge of another robot";
  EXPECT_EQ(sys.child(controller).exit_code, 1);
  const std::string log = sys.log("controller");
  EXPECT_NE(log.find("refusing to run"), std::string::npos) << log;
  EXPECT_NE(log.find("'justin19' (19 joints"), std::string::npos) << log;
  EXPECT_NE(log.find("'justin_hands' ("), std::string::npos) << log;
}

}  // namespace
}  // namespace tauguard::test

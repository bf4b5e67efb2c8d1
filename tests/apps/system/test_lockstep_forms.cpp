// Issue 12 §2: both lockstep forms as processes, against the in-process libraries. Same-state
// (state k answered with its own report) is Pipeline.LockstepTorquesEqualTheLibraries
// (test_pipeline); here the pipelined form (`controller --lockstep --pipelined`: state k
// answered with state k-1's report, every pair re-evaluated at q_k, the real-time path run
// deterministically) and a controller whose collision model is not the server's. DDS domains
// 170, 171.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "library_check.hpp"
#include "system_harness.hpp"

namespace tauguard::test {
namespace {

constexpr int kSteps = 300;

const std::string kScene = std::string(TAUGUARD_SOURCE_DIR) + "/tests/apps/system/data/reach.yaml";

TEST(LockstepForms, PipelinedTorquesEqualTheLibraries) {
  System sys(170);
  Recorder rec(sys.domain());
  sys.start("collision_server", {"--robot", "justin19"});
  sys.start("controller", {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene,
                           "--lockstep", "--pipelined", "--status-every", "50"});
  ASSERT_TRUE(rec.waitForPairsAndCommandWriters(std::chrono::seconds(120)))
      << "the recorder did not discover the collision server and controller";
  const auto bridge = sys.start(
      "sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(),
                     "--lockstep", "--steps", std::to_string(kSteps), "--wait-subscribers", "3"});
  ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(240))) << "the lockstep run did not finish";
  EXPECT_EQ(sys.child(bridge).exit_code, 0);
  rec.settleAfterLockstep(kSteps);
  expectEveryStateAnswered(rec.recorder(), kSteps);
  expectPipelineMatchesLibraries(rec.recorder(), kSteps, kScene, "pipelined lockstep", 0.9,
                                 /*pipelined=*/true);
}

TEST(LockstepForms, AControllerWithAnotherCollisionModelRefusesToRun) {
  System sys(171);
  sys.start("collision_server", {"--robot", "justin19"});
  // The same robot, its volumes from the URDF's <collision>: pairs could not be re-evaluated.
  // (Lockstep: its reach check, age 0, passes; in real time that model's 0.15 m report reach
  // is refused first, before any DDS exchange.)
  const auto controller = sys.start(
      "controller", {"--robot", source("config/robots/justin19.urdf"), "--collision",
                     source("config/robots/justin19.urdf"), "--scene", kScene, "--lockstep"});
  ASSERT_TRUE(sys.waitExit(controller, std::chrono::seconds(240)))
      << "the controller ran on beside a collision server of another model";
  EXPECT_EQ(sys.child(controller).exit_code, 1);
  const std::string log = sys.log("controller");
  EXPECT_NE(log.find("refusing to run"), std::string::npos) << log;
  EXPECT_NE(log.find("is not the controller's"), std::string::npos) << log;
}

}  // namespace
}  // namespace tauguard::test

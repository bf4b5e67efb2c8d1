// Issue 16 §4, Tests: the shipped scenes of robots nobody here designed, as multi-process
// lockstep runs. config/scenes/panda.yaml (the hand passes beside its own base) and yumi.yaml
// (the right gripper passes in front of the left one) name the models `tauguard fit` wrote
// (config/robots/fitted/). The real sim_bridge (--lockstep, the scene's whole duration),
// collision_server and controller (--scene) on DDS domains 207 and 208; a recorder in this
// process.
//
// Asserted, per recorded state, against the in-process libraries:
//  - pairs and torques equal the libraries' to 1e-12 (library_check.hpp, with the scene's robot);
//  - no pair of the collision model penetrates (the libraries' distance at the recorded q, every
//    checked pair, not only the reported ones);
//  - the avoidance acted: pairs were active (library_check.hpp); on YuMi the watched gripper
//    pair came within the controller's d0 (the Panda's hand passes its base just outside it,
//    while its wrist and finger pairs are active);
//  - the task recovered: the task link ends within 1.5 cm of where it started (the waypoints
//    end at offset 0);
//  - no joint moved faster than the services accept (1.5x its URDF velocity limit).
// Skipped, with the reason, in a clone without ../shared (the URDFs are third-party robots).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "library_check.hpp"
#include "services/model/kinematics.hpp"
#include "system_harness.hpp"
#include "tests/support/robots.hpp"

namespace tauguard::test {
namespace {

void runSceneLockstep(int domain, const std::string& name, bool watched_in_field) {
  const std::string scene_path = source("config/scenes/" + name + ".yaml");
  const controller::SceneRobot robot = controller::loadSceneRobot(scene_path);
  ASSERT_TRUE(robot.named()) << scene_path << " names no robot";
  const collision::RobotSetup setup = collision::loadRobot(robot.collision);
  const model::Model& m = setup.model;
  const controller::Scene scene = controller::loadScene(scene_path, m.nv);
  const controller::Config law = controller::loadConfigFile(scene.controller_config);
  const double d0 = law.potential.d0;
  const int steps = static_cast<int>(std::lround(scene.duration / 0.001));
  std::ostringstream q0;
  for (std::size_t i = 0; i < scene.q0.size(); ++i) q0 << (i ? "," : "") << scene.q0[i];

  System sys(domain);
  Recorder rec(sys.domain(), static_cast<std::uint32_t>(m.nv));
  sys.start("collision_server", {"--robot", robot.collision});
  sys.start("controller", {"--scene", scene_path, "--lockstep", "--status-every", "500"});
  ASSERT_TRUE(rec.waitForPairsAndCommandWriters(std::chrono::seconds(120)))
      << "the recorder did not discover the collision server and controller";
  const auto bridge =
      sys.start("sim_bridge", {"--robot", robot.urdf, "--q0", q0.str(), "--lockstep", "--steps",
                               std::to_string(steps), "--wait-subscribers", "3"});
  ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(600))) << "the lockstep run did not finish";
  EXPECT_EQ(sys.child(bridge).exit_code, 0) << sys.log("sim_bridge");
  rec.settleAfterLockstep(steps);
  expectEveryStateAnswered(rec.recorder(), steps);
  expectPipelineMatchesLibraries(rec.recorder(), steps, scene_path, name + " lockstep", 0.9, false,
                                 0.9, robot.collision);

  // Every checked pair of the model, at each recorded state, by the libraries.
  const collision::CollisionModel& every = setup.collision;
  collision::CollisionData cd(m, every);
  model::Data data(m);
  const int task = m.linkIndex(scene.task_link);
  ASSERT_GE(task, 0) << scene.task_link;
  const int wa = m.linkIndex(scene.watch.at(0)), wb = m.linkIndex(scene.watch.at(1));
  double min_pair = std::numeric_limits<double>::infinity(), min_watched = min_pair;
  std::string closest;
  Eigen::Vector3d p_first = Eigen::Vector3d::Zero(), p_last = p_first;
  std::uint64_t first = 0, last = 0;
  const auto states = rec.recorder().states();
  ASSERT_FALSE(states.empty());
  Eigen::VectorXd fastest = Eigen::VectorXd::Zero(m.nv);  // max |dq| / velocity limit
  for (const auto& [seq, s] : states) {
    const Eigen::VectorXd q = vec(s.q(), m.nv);
    for (int k = 0; k < m.nv; ++k)
      if (m.joints[static_cast<std::size_t>(k)].velocity_limit > 0)
        fastest[k] = std::max(fastest[k], std::abs(s.dq()[static_cast<std::size_t>(k)]) /
                                              m.joints[static_cast<std::size_t>(k)].velocity_limit);
    collision::computeDistances(m, every, cd, q);  // places every volume at q
    for (const collision::VolumePair& vp : every.pairs) {
      const double d = collision::pairDistance(every, cd, vp).distance;
      const int la = every.volumes[static_cast<std::size_t>(vp.a)].link;
      const int lb = every.volumes[static_cast<std::size_t>(vp.b)].link;
      if (d < min_pair) {
        min_pair = d;
        closest = m.links[static_cast<std::size_t>(la)].name + "-" +
                  m.links[static_cast<std::size_t>(lb)].name + " at state " + std::to_string(seq);
      }
      if ((la == wa && lb == wb) || (la == wb && lb == wa)) min_watched = std::min(min_watched, d);
    }
    model::forwardKinematics(m, data, q);
    const Eigen::Vector3d p = model::linkPlacement(m, data, task).p;
    if (seq == states.begin()->first) p_first = p, first = seq;
    p_last = p, last = seq;
  }
  // A full report (more pairs in range than its 64) leaves the farthest out and gives the
  // distance of the closest one left out; the law then shifts every distance by what that
  // cutoff lacks of its reach max(d0, z2) (docs/collision.md, "Query"), weakening every force.
  // In these scenes the cutoff must stay beyond the reach: no force was ever weakened.
  const double reach = controller::reachDistance(law);
  std::uint32_t worst_overflow = 0, most_pairs = 0;
  double lowest_cutoff = std::numeric_limits<double>::infinity();
  for (const auto& [seq, p] : rec.recorder().pairs()) {
    worst_overflow = std::max(worst_overflow, p.overflow());
    most_pairs = std::max(most_pairs, p.n());
    if (p.overflow() > 0) lowest_cutoff = std::min(lowest_cutoff, p.cutoff_distance());
  }
  EXPECT_GE(lowest_cutoff, reach) << "a full report's cutoff came within the law's reach " << reach
                                  << " m (" << worst_overflow << " pairs left out)";
  EXPECT_EQ(first, 0u) << "the recorder missed the first state";
  EXPECT_GE(last + 1, static_cast<std::uint64_t>(steps) - 5) << "the recorder missed the end";
  int fastest_joint = 0;
  fastest.maxCoeff(&fastest_joint);
  std::printf("%s: fastest joint %s at %.2f x its velocity limit\n", name.c_str(),
              m.joints[static_cast<std::size_t>(fastest_joint)].name.c_str(),
              fastest[fastest_joint]);
  // A run a real robot could make: within the services' plausibility bound (1.5x the URDF's
  // velocity limits, model::StatePlausibilityOptions), which refuses faster states.
  EXPECT_LE(fastest[fastest_joint], 1.5) << m.joints[static_cast<std::size_t>(fastest_joint)].name;
  EXPECT_GT(min_pair, 0.0) << "a pair penetrated: " << closest;
  if (watched_in_field) {
    EXPECT_LT(min_watched, d0) << "the watched pair never came into the field";
  }
  const double final_error = (p_last - p_first).norm();
  EXPECT_LT(final_error, 0.015) << "the task link did not come back";
  std::printf(
      "%s: %d states, smallest pair distance %.4f m (%s), watched pair %.4f m (d0 %.3f m), task "
      "link %.4f m from its start at the end; at most %u pairs in a report, %u left out of "
      "one, closest left out %.4f m (reach %.3f m)\n",
      name.c_str(), steps, min_pair, closest.c_str(), min_watched, d0, final_error, most_pairs,
      worst_overflow, lowest_cutoff, reach);
}

TEST(RobotScenes, PandaHandPassesItsBaseNeverTouchesAndComesBack) {
  TAUGUARD_SKIP_WITHOUT_SHARED(sharedRobot("panda/panda.urdf"));
  runSceneLockstep(207, "panda", false);
}

TEST(RobotScenes, YumiGripperPassesTheOtherNeverTouchesAndComesBack) {
  TAUGUARD_SKIP_WITHOUT_SHARED(sharedRobot("yumi/yumi.urdf"));
  runSceneLockstep(208, "yumi", true);
}

}  // namespace
}  // namespace tauguard::test

// The controller core: contact freshness and the safe behaviour, truncation shift, scenes.
#include <gtest/gtest.h>

#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "law_fixture.hpp"
#include "services/common/yaml_params.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::controller {
namespace {

const std::string kScene = std::string(TAUGUARD_SOURCE_DIR) + "/config/scenes/exp2.yaml";

TEST(Scene, CubicTimeScalingReachesEachWaypointAtRestWithPeak15TimesTheMean) {
  const test::TestRobot robot = test::loadTwoArmRobot();
  const Scene scene = loadScene(kScene, robot.model.nv);
  ASSERT_EQ(scene.waypoints.size(), 2u);
  const Eigen::Vector3d p0(0.6, -0.1, 1.1);
  const TcpTrajectory traj(scene, p0, Eigen::Matrix3d::Identity());
  const Waypoint& w = scene.waypoints[0];
  const double t0 = scene.start_delay, T = w.duration;
  EXPECT_LE((traj.at(0.0).p - p0).norm(), 1e-15);
  EXPECT_LE((traj.at(t0 + T).p - (p0 + w.offset)).norm(), 1e-12);
  EXPECT_LE(traj.at(t0 + T).twist.norm(), 1e-12);
  EXPECT_LE((traj.at(t0 + T / 2).p - (p0 + 0.5 * w.offset)).norm(), 1e-12);
  // Peak speed at mid-segment: 1.5 x mean (the paper's 0.6 m/s for 0.8 m in 2 s).
  EXPECT_NEAR(traj.at(t0 + T / 2).twist.head<3>().norm(), 1.5 * w.offset.norm() / T, 1e-12);
  // Finite differences of the position equal the twist.
  const double h = 1e-6, t = t0 + 0.3 * T;
  EXPECT_LE(((traj.at(t + h).p - traj.at(t - h).p) / (2 * h) - traj.at(t).twist.head<3>()).norm(), 1e-6);
}

TEST(Scene, ErrorsNameFileFieldReason) {
  const std::string path = ::testing::TempDir() + "/scene_bad.yaml";
  auto expectError = [&](const char* text, const std::string& field) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
    try {
      loadScene(path, 19);
      ADD_FAILURE() << "no error for " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expectError("waypoints: []\n", "waypoints");
  expectError("q0: [1, 2]\nwaypoints: [{offset: [0, 0, 0], duration: 1}]\n", "q0");
  expectError("waypoints: [{offset: [0, 0], duration: 1}]\n", "waypoints[0].offset");
  expectError("waypoints: [{offset: [0, 0, 0], duration: -1}]\n", "waypoints[0].duration");
  expectError("waypoints: [{offset: [0, 0, 0], duration: 1}]\nspeed: 3\n", "speed");
  expectError("repeat: true\nwaypoints: [{offset: [0.1, 0, 0], duration: 1}]\n", "repeat");
}

TEST(Scene, ARepeatingSceneStartsItsWaypointsAgainWithoutAJump) {
  const test::TestRobot robot = test::loadTwoArmRobot();
  const Scene once = loadScene(kScene, robot.model.nv);
  const Scene soak = loadScene(std::string(TAUGUARD_SOURCE_DIR) + "/config/scenes/soak.yaml", robot.model.nv);
  ASSERT_TRUE(soak.repeat);
  const Eigen::Vector3d p0(0.6, -0.1, 1.1);
  const TcpTrajectory a(once, p0, Eigen::Matrix3d::Identity()), b(soak, p0, Eigen::Matrix3d::Identity());
  double loop = 0;
  for (const auto& w : soak.waypoints) loop += w.duration;
  // The first pass is exp2's; later passes repeat it; the seam is continuous in p and twist.
  for (double t : {1.2, 1.7, 3.1, 4.9})
    for (int pass = 0; pass < 4; ++pass) {
      EXPECT_LE((b.at(t + pass * loop).p - a.at(t).p).norm(), 1e-9) << t << " pass " << pass;
      EXPECT_LE((b.at(t + pass * loop).twist - a.at(t).twist).norm(), 1e-9);
    }
  const double seam = soak.start_delay + loop, h = 1e-7;
  EXPECT_LE((b.at(seam + h).p - b.at(seam - h).p).norm(), 1e-9);
  EXPECT_LE((b.at(seam + h).twist - b.at(seam - h).twist).norm(), 1e-6);
  // Without repeat the last waypoint is held.
  EXPECT_LE((a.at(once.start_delay + loop + 7.0).p - p0).norm(), 1e-12);
}

class ControllerCoreTest : public ::testing::Test {
 protected:
  ControllerCoreTest() : robot_(test::loadTwoArmRobot()), scene_(loadScene(kScene, robot_.model.nv)), config_(loadConfigFile(scene_.controller_config)) {
    q_ = Eigen::Map<const Eigen::VectorXd>(scene_.q0.data(), robot_.model.nv);
    qd_ = Eigen::VectorXd::Constant(robot_.model.nv, 0.05);
    model::Data d(robot_.model);
    model::forwardKinematics(robot_.model, d, q_);
    test::SpherePair hands;
    hands.link_a = robot_.model.linkIndex("left_hand");
    hands.link_b = robot_.model.linkIndex("right_hand");
    const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    const double gap = (model::pointPosition(robot_.model, d, hands.link_a, origin) - model::pointPosition(robot_.model, d, hands.link_b, origin)).norm();
    hands.radius = gap - 0.07;  // d = 0.07 m: inside d0 and the transition
    pairs_ = {test::makeContact(robot_.model, d, hands)};
  }
  ContactReport report(double reporting) const { return {std::span<const ContactPair>(pairs_), reporting, reporting, 0}; }
  test::TestRobot robot_;
  Scene scene_;
  Config config_;
  Eigen::VectorXd q_, qd_;
  std::vector<ContactPair> pairs_;
};

TEST_F(ControllerCoreTest, NoContactsLocksLowerTasksAndDamps) {
  ControllerCore core(robot_.model, config_, &scene_, 0.001, 2.0);
  const Eigen::VectorXd with = core.compute(0, q_, qd_, Contacts::Fresh, report(0.15));
  EXPECT_EQ(core.contacts(), Contacts::Fresh);
  EXPECT_EQ(core.law().n_pairs, 1);
  const Eigen::VectorXd none = core.compute(1, q_, qd_, Contacts::None, {});
  EXPECT_EQ(core.contacts(), Contacts::None);
  // Locked: the law without level b and without pairs, minus D_lock qd.
  Config locked = config_;
  locked.cartesian.enabled = false;
  locked.posture.enabled = false;
  LawData ref(robot_.model, locked);
  Targets t;
  const Eigen::VectorXd expected = step(robot_.model, locked, ref, q_, qd_, {}, t) - 2.0 * qd_;
  EXPECT_LE((none - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((with - none).norm(), 1e-3);
}

TEST_F(ControllerCoreTest, AReportShorterThanTheLawsReachIsNotUsed) {
  ControllerCore core(robot_.model, config_, &scene_, 0.001, 2.0);
  ASSERT_GT(reachDistance(config_), 0.12);
  core.compute(0, q_, qd_, Contacts::Fresh, report(0.12));  // pairs between 0.12 m and z2 would be missing
  EXPECT_EQ(core.contacts(), Contacts::None);
  core.compute(1, q_, qd_, Contacts::Fresh, report(reachDistance(config_)));
  EXPECT_EQ(core.contacts(), Contacts::Fresh);
}

TEST_F(ControllerCoreTest, TruncationShiftsDistancesByReportingMinusCutoff) {
  ControllerCore core(robot_.model, config_, &scene_, 0.001, 2.0);
  ContactReport r{std::span<const ContactPair>(pairs_), 0.15, 0.09, 3};  // overflowed: the 4th pair was at 0.09 m
  core.compute(0, q_, qd_, Contacts::Fresh, r);
  EXPECT_NEAR(core.law().pairs[0].distance, pairs_[0].distance + 0.06, 1e-15);
  EXPECT_NEAR(core.minDistance(), pairs_[0].distance, 1e-15);  // reported as measured
}

}  // namespace
}  // namespace tauguard::controller

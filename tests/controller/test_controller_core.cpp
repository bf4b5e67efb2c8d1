// The controller core: contact freshness and the safe behaviour, truncation shift, scenes.
#include <gtest/gtest.h>

#include "tests/support/config_error.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "law_fixture.hpp"
#include "services/config/config_reader.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/alloc_counter.hpp"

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
  EXPECT_LE(((traj.at(t + h).p - traj.at(t - h).p) / (2 * h) - traj.at(t).twist.head<3>()).norm(),
            1e-6);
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

// Issue 11 §2: a misspelled key, a key given twice, a zero duration: errors with file, line, field.
TEST(Scene, SilentAcceptanceCasesAreErrorsWithTheirLine) {
  const std::string path = ::testing::TempDir() + "/scene_strict.yaml";
  auto expectError = [&](const char* text, int line, const std::string& field,
                         const std::string& reason) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
    tauguard::test::expectConfigError([&] { loadScene(path, 19); }, path, line, field, reason);
  };
  expectError("waypoints:\n  - offset: [0, 0, 0]\n    duraton: 1\n", 2, "waypoints[0].duration",
              "missing (required); 'duraton' at line 3 looks like a misspelling of it");
  expectError("waypoints:\n  - offset: [0, 0, 0]\n    duration: 1\n    speed: 2\n", 4,
              "waypoints[0].speed", "unknown key");
  expectError("start_dealy: 1\nwaypoints: [{offset: [0, 0, 0], duration: 1}]\n", 1, "start_dealy",
              "did you mean 'start_delay'?");
  expectError("duration: 5\nwaypoints: [{offset: [0, 0, 0], duration: 1}]\nduration: 8\n", 3,
              "duration", "duplicate key (first given at line 1");
  expectError("waypoints:\n  - offset: [0, 0, 0]\n    duration: 0\n", 3, "waypoints[0].duration",
              "must be > 0, got 0");
  expectError("waypoints:\n  - offset: [0, 0, x]\n    duration: 1\n", 2, "waypoints[0].offset[2]",
              "must be a number, got 'x'");
  expectError("controller: nowhere.yaml\nwaypoints: [{offset: [0, 0, 0], duration: 1}]\n", 1,
              "controller", "no such file: 'nowhere.yaml' (resolved against the scene's folder");
}

// Issue 16 §4: a scene names its robot (resolved against the scene's folder) and its task link,
// which moves level b's Cartesian impedance instead of the controller file's cartesian.link.
TEST(Scene, ItsRobotAndTaskLinkAreResolvedAndChecked) {
  const std::string src = TAUGUARD_SOURCE_DIR;
  const SceneRobot r = loadSceneRobot(kScene);
  EXPECT_EQ(r.collision, src + "/config/robots/justin19.collision.yaml");
  EXPECT_EQ(r.urdf, src + "/config/robots/justin19.urdf");  // the collision model's robot:
  EXPECT_TRUE(r.bridge.empty());
  EXPECT_GT(r.line, 0);
  const model::Model m = model::loadUrdfFile(r.urdf);
  const Scene scene = loadScene(kScene, m.nv);
  EXPECT_EQ(scene.task_link, "right_tcp");
  EXPECT_EQ(scene.robot.collision, r.collision);

  const std::string path = ::testing::TempDir() + "/scene_robot.yaml";
  auto write = [&](const std::string& text) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
  };
  const std::string wp = "waypoints: [{offset: [0, 0, 0], duration: 1}]\n";
  auto expectError = [&](const std::string& text, int line, const std::string& field,
                         const std::string& reason) {
    write(text);
    tauguard::test::expectConfigError([&] { loadScene(path, 19); }, path, line, field, reason);
  };
  expectError("robot: {}\n" + wp, 1, "robot", "must name the robot's urdf, its collision model");
  expectError("robot: {urdf: nowhere.urdf}\n" + wp, 1, "robot.urdf",
              "no such file: 'nowhere.urdf'");
  expectError("robot: {urdf: " + src + "/config/robots/justin19.urdf, collision: " + src +
                  "/config/robots/justin_hands.collision.yaml}\n" + wp,
              1, "robot.collision", "the collision model is of");
  expectError("robot: {urdf: x.urdf, speed: 1}\n" + wp, 1, "robot.speed", "unknown key");
  expectError("task: {link: right_tcp, waypoints: [{offset: [0, 0, 0], duration: 1}]}\n" + wp, 2,
              "waypoints", "give the waypoints inside `task:`");
  expectError("task: {waypoints: [{offset: [0, 0, 0], duration: 1}]}\n", 1, "task.link",
              "missing (required)");
  expectError("watch: [left_hand]\n" + wp, 1, "watch", "must be a link pair");

  // The task link against the robot: checked by the core, which moves it instead of the file's.
  const Config law = loadConfigFile(src + "/config/scenes/exp2.controller.yaml");
  ASSERT_EQ(law.cartesian.link, "right_tcp");
  write("task:\n  link: left_tcp\n  waypoints: [{offset: [0, 0, 0], duration: 1}]\n");
  const Scene left = loadScene(path, m.nv);
  const ControllerCore core(m, law, &left, 0.001, 2.0, nullptr);
  EXPECT_EQ(core.config().cartesian.link, "left_tcp");
  Config off = law;
  off.cartesian.enabled = false;
  tauguard::test::expectConfigError([&] { ControllerCore(m, off, &left, 0.001, 2.0, nullptr); },
                                    path, 2, "task.link", "cartesian.enabled: false");
  write("task:\n  link: left_tpc\n  waypoints: [{offset: [0, 0, 0], duration: 1}]\n");
  const Scene typo = loadScene(path, m.nv);
  tauguard::test::expectConfigError([&] { checkSceneLinks(typo, m); }, path, 2, "task.link",
                                    "no link 'left_tpc' in the robot 'justin19'");
}

TEST(Scene, ARepeatingSceneStartsItsWaypointsAgainWithoutAJump) {
  const test::TestRobot robot = test::loadTwoArmRobot();
  const Scene once = loadScene(kScene, robot.model.nv);
  const Scene soak =
      loadScene(std::string(TAUGUARD_SOURCE_DIR) + "/config/scenes/soak.yaml", robot.model.nv);
  ASSERT_TRUE(soak.repeat);
  const Eigen::Vector3d p0(0.6, -0.1, 1.1);
  const TcpTrajectory a(once, p0, Eigen::Matrix3d::Identity()),
      b(soak, p0, Eigen::Matrix3d::Identity());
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
  ControllerCoreTest()
      : robot_(test::loadTwoArmRobot()),
        scene_(loadScene(kScene, robot_.model.nv)),
        config_(loadConfigFile(scene_.controller_config)) {
    q_ = Eigen::Map<const Eigen::VectorXd>(scene_.q0.data(), robot_.model.nv);
    qd_ = Eigen::VectorXd::Constant(robot_.model.nv, 0.05);
    model::Data d(robot_.model);
    model::forwardKinematics(robot_.model, d, q_);
    test::SpherePair hands;
    hands.link_a = robot_.model.linkIndex("left_hand");
    hands.link_b = robot_.model.linkIndex("right_hand");
    const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    const double gap = (model::pointPosition(robot_.model, d, hands.link_a, origin) -
                        model::pointPosition(robot_.model, d, hands.link_b, origin))
                           .norm();
    hands.radius = gap - 0.07;  // d = 0.07 m: inside d0 and the transition
    pairs_ = {test::makeContact(robot_.model, d, hands)};
  }
  ContactReport report(double reporting) const {
    return {std::span<const ContactPair>(pairs_), reporting, reporting, 0};
  }
  test::TestRobot robot_;
  Scene scene_;
  Config config_;
  Eigen::VectorXd q_, qd_;
  std::vector<ContactPair> pairs_;
};

TEST_F(ControllerCoreTest, NoContactsLocksLowerTasksAndDamps) {
  ControllerCore core(robot_.model, config_, &scene_, 0.001, 2.0, nullptr);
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
  ControllerCore core(robot_.model, config_, &scene_, 0.001, 2.0, nullptr);
  ASSERT_GT(reachDistance(config_), 0.12);
  core.compute(0, q_, qd_, Contacts::Fresh,
               report(0.12));  // pairs between 0.12 m and z2 would be missing
  EXPECT_EQ(core.contacts(), Contacts::None);
  core.compute(1, q_, qd_, Contacts::Fresh, report(reachDistance(config_)));
  EXPECT_EQ(core.contacts(), Contacts::Fresh);
}

TEST_F(ControllerCoreTest, TruncationShiftsDistancesByReachMinusCutoff) {
  ControllerCore core(robot_.model, config_, &scene_, 0.001, 2.0, nullptr);
  ContactReport r{std::span<const ContactPair>(pairs_), 0.19, 0.09,
                  3};  // overflowed: the 4th pair was at 0.09 m
  core.compute(0, q_, qd_, Contacts::Fresh, r);
  // Shifted so that the pair left out would sit at the law's reach max(d0, z2), not at the
  // reporting distance (its margin beyond the reach would weaken every force).
  const double shift = reachDistance(config_) - 0.09;
  EXPECT_NEAR(core.truncationShift(), shift, 1e-15);
  EXPECT_NEAR(core.law().pairs[0].distance, pairs_[0].distance + shift, 1e-15);
  // A cutoff beyond the reach shifts nothing: the pairs left out have no force anyway.
  core.compute(1, q_, qd_, Contacts::Fresh,
               {std::span<const ContactPair>(pairs_), 0.19, reachDistance(config_) + 0.01, 3});
  EXPECT_EQ(core.truncationShift(), 0.0);
  EXPECT_NEAR(core.minDistance(), pairs_[0].distance, 1e-15);  // reported as measured
}

// ---- Controller-side truncation (issue 11 §6): max_pairs below the report's count --------

/// Three pairs of distinct links at chosen distances, inside the law's reach.
std::vector<ContactPair> threePairs(const test::TestRobot& robot, const Eigen::VectorXd& q,
                                    double d_a, double d_b, double d_c) {
  model::Data d(robot.model);
  model::forwardKinematics(robot.model, d, q);
  std::vector<ContactPair> out;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& [a, b] = robot.link_pairs[i];
    test::SpherePair s{robot.model.linkIndex(a), robot.model.linkIndex(b), Eigen::Vector3d::Zero(),
                       Eigen::Vector3d::Zero(), 0.0};
    out.push_back(test::makeContact(robot.model, d, s));
  }
  out[0].distance = d_a, out[1].distance = d_b, out[2].distance = d_c;
  return out;
}

TEST_F(ControllerCoreTest, OwnTruncationShiftsByTheClosestPairLeftOut) {
  Config two = config_;
  two.max_pairs = 2;
  ControllerCore core(robot_.model, two, &scene_, 0.001, 2.0, nullptr);
  const double R = reachDistance(config_);  // reported up to exactly the law's reach
  const std::vector<ContactPair> pairs = threePairs(robot_, q_, R - 0.05, R - 0.08, R - 0.04);
  core.compute(0, q_, qd_, Contacts::Fresh, {std::span<const ContactPair>(pairs), R, R, 0});
  // Kept: the two closest, each at d + (R - (R - 0.04)); the pair at R - 0.04 is left out.
  EXPECT_NEAR(core.truncationShift(), 0.04, 1e-15);
  ASSERT_EQ(core.law().n_pairs, 2);
  EXPECT_EQ(core.usedPair(0).link_a, pairs[0].link_a);
  EXPECT_EQ(core.usedPair(1).link_a, pairs[1].link_a);
  EXPECT_NEAR(core.usedPair(0).distance, R - 0.01, 1e-15);
  EXPECT_NEAR(core.usedPair(1).distance, R - 0.04, 1e-15);
  EXPECT_NEAR(core.minDistance(), R - 0.08, 1e-15);
  // The server's cutoff, when smaller, wins: overflowed at R - 0.045 -> shift 0.045.
  core.compute(1, q_, qd_, Contacts::Fresh, {std::span<const ContactPair>(pairs), R, R - 0.045, 4});
  EXPECT_NEAR(core.truncationShift(), 0.045, 1e-15);
  // Equals the server having truncated to the same two pairs with the same cutoff.
  ControllerCore wide(robot_.model, config_, &scene_, 0.001, 2.0, nullptr);
  const std::vector<ContactPair> kept = {pairs[0], pairs[1]};
  const Eigen::VectorXd a =
      core.compute(2, q_, qd_, Contacts::Fresh, {std::span<const ContactPair>(pairs), R, R, 0});
  const Eigen::VectorXd b = wide.compute(2, q_, qd_, Contacts::Fresh,
                                         {std::span<const ContactPair>(kept), R, R - 0.04, 1});
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(ControllerCoreTest, APairCrossingTheControllersLimitEntersWithoutAJump) {
  // max_pairs 2 of 3: the third pair's distance sweeps through the second's, so the kept set
  // changes at d_c = 0.07. Before: min(size, max_pairs) cut the report after two pairs,
  // whatever their distances (a pair with force dropped). Now the torque is continuous.
  Config two = config_;
  two.max_pairs = 2;
  ControllerCore core(robot_.model, two, &scene_, 0.001, 2.0, nullptr);
  const double R = reachDistance(config_);
  auto tauAt = [&](double d_c) {
    const std::vector<ContactPair> p = threePairs(robot_, q_, 0.04, 0.07, d_c);
    return Eigen::VectorXd(
        core.compute(0, q_, qd_, Contacts::Fresh, {std::span<const ContactPair>(p), R, R, 0}));
  };
  // The difference across the switch shrinks with the step (a jump would stay): ~sqrt(h) here.
  auto across = [&](double h) { return (tauAt(0.07 - h) - tauAt(0.07 + h)).norm(); };
  EXPECT_LT(across(1e-9), 0.03 * across(1e-5)) << across(1e-9) << " vs " << across(1e-5);
  EXPECT_LT(across(1e-9), 1e-3);
  // The closer pair is the one kept: at d_c = 0.05 the pairs at 0.04 and 0.05 act, 0.07 is left
  // out.
  tauAt(0.05);
  const std::vector<ContactPair> p3 = threePairs(robot_, q_, 0.04, 0.07, 0.05);
  ASSERT_EQ(core.law().n_pairs, 2);
  for (int i = 0; i < 2; ++i)
    EXPECT_NE(core.usedPair(static_cast<std::size_t>(i)).link_a * 1000 +
                  core.usedPair(static_cast<std::size_t>(i)).link_b,
              p3[1].link_a * 1000 + p3[1].link_b);
  // And the pairs do act: without them the torque differs by much more than that.
  const Eigen::VectorXd none =
      core.compute(0, q_, qd_, Contacts::Fresh, {std::span<const ContactPair>(), R, R, 0});
  const std::vector<ContactPair> p = threePairs(robot_, q_, 0.04, 0.07, 0.5);
  const Eigen::VectorXd one = core.compute(0, q_, qd_, Contacts::Fresh,
                                           {std::span<const ContactPair>(p.data(), 1), R, R, 0});
  EXPECT_GT((one - none).norm(), 1.0);
}

TEST_F(ControllerCoreTest,
       MaxPairsBelowOneIsRefused) {  // by LawData, before the truncation buffers are sized
  Config zero = config_;
  zero.max_pairs = 0;
  EXPECT_THROW(ControllerCore(robot_.model, zero, &scene_, 0.001, 2.0, nullptr),
               std::invalid_argument);
}

TEST_F(ControllerCoreTest, ComputeAllocatesNothingWithOwnTruncation) {
  Config two = config_;
  two.max_pairs = 2;
  ControllerCore core(robot_.model, two, &scene_, 0.001, 2.0, nullptr);
  const std::vector<ContactPair> p = threePairs(robot_, q_, 0.04, 0.07, 0.06);
  const ContactReport r{std::span<const ContactPair>(p), 0.15, 0.15, 0};
  core.compute(0, q_, qd_, Contacts::Fresh, r);
  test::AllocationCounter::start();
  for (std::uint64_t k = 1; k < 20; ++k)
    core.compute(k, q_, qd_, k % 3 ? Contacts::Fresh : Contacts::None, r);
  EXPECT_EQ(test::AllocationCounter::stop(), 0);
}

// ---- Law faults (issue 11 §6): the core reads LawData::faults every cycle and reports them --

/// The model with a movable body without children made massless: M(q) has a zero row.
model::Model withMasslessLeaf(const model::Model& m) {
  model::Model out = m;
  for (int k = m.nv - 1; k >= 0; --k) {
    bool has_child = false;
    for (int j = 0; j < m.nv; ++j)
      has_child = has_child || m.parent[static_cast<std::size_t>(j)] == k;
    if (!has_child) {
      out.inertia[static_cast<std::size_t>(k)] = model::Inertia{};
      return out;
    }
  }
  throw std::runtime_error("no leaf body");
}

TEST_F(ControllerCoreTest, ASingularMassMatrixIsReportedAndAnsweredWithTheSafeTorqueWithoutDLock) {
  const model::Model massless = withMasslessLeaf(robot_.model);
  Config c = config_;
  c.safe_joint_damping = 3.0;
  ControllerCore core(massless, c, &scene_, 0.001, 2.0, nullptr);
  model::Data md(massless);
  model::computeAll(massless, md, q_, qd_);
  const Eigen::VectorXd safe = md.g - 3.0 * qd_;
  // Fresh pairs: the full law cannot run; the safe torque, the bit, its start, one cycle counted.
  const Eigen::VectorXd fresh = core.compute(0, q_, qd_, Contacts::Fresh, report(0.15));
  EXPECT_EQ(core.faults().faults, kInertiaNotPositiveDefinite);
  EXPECT_EQ(core.faults().began, kInertiaNotPositiveDefinite);
  EXPECT_EQ(core.faults().ended, kLawFaultNone);
  EXPECT_EQ(core.faults().inertia_cycles, 1U);
  EXPECT_EQ(core.faults().impedance_cycles, 0U);
  EXPECT_EQ(core.faults().fault_cycles, 1U);
  EXPECT_TRUE(fresh.isApprox(safe, 1e-14)) << (fresh - safe).norm();
  // No contact pairs: the same safe torque; D_lock (2.0) is not added to D_safe (3.0).
  const Eigen::VectorXd none = core.compute(1, q_, qd_, Contacts::None, {});
  EXPECT_EQ(core.faults().faults, kInertiaNotPositiveDefinite);
  EXPECT_EQ(core.faults().began, kLawFaultNone);  // it goes on, it did not start again
  EXPECT_EQ(core.faults().inertia_cycles, 2U);
  EXPECT_TRUE(none.isApprox(safe, 1e-14))
      << (none - safe).norm() << " (D_lock added: " << (none - (safe - 2.0 * qd_)).norm() << ")";
  EXPECT_EQ(lawFaultName(core.faults().faults),
            std::string("M(q) not positive definite: safe torque g - D_safe q'"));
}

TEST_F(ControllerCoreTest, ANonFiniteMassMatrixStartsAndEndsAFaultThatIsCounted) {
  ControllerCore core(robot_.model, config_, &scene_, 0.001, 2.0, nullptr);
  core.compute(0, q_, qd_, Contacts::Fresh, report(0.15));
  ASSERT_EQ(core.faults().faults, kLawFaultNone);
  ASSERT_EQ(core.faults().fault_cycles, 0U);
  Eigen::VectorXd q_nan = q_;
  q_nan[3] = std::numeric_limits<double>::quiet_NaN();
  for (std::uint64_t k = 1; k <= 3; ++k) {
    core.compute(k, q_nan, qd_, k == 2 ? Contacts::None : Contacts::Fresh,
                 report(0.15));  // both law instances report
    EXPECT_EQ(core.faults().faults, kInertiaNotPositiveDefinite) << k;
    EXPECT_EQ(core.faults().began, k == 1 ? kInertiaNotPositiveDefinite : kLawFaultNone) << k;
  }
  core.compute(4, q_, qd_, Contacts::Fresh, report(0.15));
  EXPECT_EQ(core.faults().faults, kLawFaultNone);
  EXPECT_EQ(core.faults().ended, kInertiaNotPositiveDefinite);
  EXPECT_EQ(core.faults().inertia_cycles, 3U);
  EXPECT_EQ(core.faults().fault_cycles, 3U);
  EXPECT_EQ(core.law().n_pairs, 1);  // the full law again
  core.compute(5, q_, qd_, Contacts::Fresh, report(0.15));
  EXPECT_EQ(core.faults().ended, kLawFaultNone);
}

TEST_F(ControllerCoreTest, ANaNTargetDropsLevelBAndIsReportedUntilASoundTarget) {
  ControllerCore core(robot_.model, config_, nullptr, 0.001, 2.0,
                      nullptr);  // no scene: targets from setTarget (task_target)
  ASSERT_TRUE(config_.cartesian.enabled);
  core.compute(0, q_, qd_, Contacts::Fresh, report(0.15));
  const CartesianTarget held = core.target();
  ASSERT_EQ(core.faults().faults, kLawFaultNone);
  CartesianTarget bad = held;
  bad.p.y() = std::numeric_limits<double>::quiet_NaN();
  core.setTarget(bad);
  const Eigen::VectorXd tau = core.compute(1, q_, qd_, Contacts::Fresh, report(0.15));
  EXPECT_EQ(core.faults().faults, kImpedanceFailed);
  EXPECT_EQ(core.faults().began, kImpedanceFailed);
  EXPECT_EQ(core.faults().impedance_cycles, 1U);
  EXPECT_EQ(core.faults().inertia_cycles, 0U);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_TRUE(core.law().tau_b.isZero(0));
  EXPECT_EQ(core.law().n_pairs, 1);  // the avoidance acts as usual
  // Locked (no pairs): level b is off anyway, nothing fails; with pairs again it fails again.
  core.compute(2, q_, qd_, Contacts::None, {});
  EXPECT_EQ(core.faults().faults, kLawFaultNone);
  EXPECT_EQ(core.faults().ended, kImpedanceFailed);
  core.compute(3, q_, qd_, Contacts::Fresh, report(0.15));
  EXPECT_EQ(core.faults().began, kImpedanceFailed);
  core.setTarget(held);
  core.compute(4, q_, qd_, Contacts::Fresh, report(0.15));
  EXPECT_EQ(core.faults().faults, kLawFaultNone);
  EXPECT_EQ(core.faults().ended, kImpedanceFailed);
  EXPECT_EQ(core.faults().impedance_cycles, 2U);
  EXPECT_EQ(core.faults().fault_cycles, 2U);
  EXPECT_GT(core.law().tau_b.norm(), 0.0);
}

TEST_F(ControllerCoreTest, ReportingFaultsAllocatesNothing) {
  const model::Model massless = withMasslessLeaf(robot_.model);
  ControllerCore singular(massless, config_, &scene_, 0.001, 2.0, nullptr);
  ControllerCore core(robot_.model, config_, nullptr, 0.001, 2.0, nullptr);
  const ContactReport r = report(0.15);
  singular.compute(0, q_, qd_, Contacts::Fresh, r);
  core.compute(0, q_, qd_, Contacts::Fresh, r);
  CartesianTarget bad = core.target(), good = core.target();
  bad.p.x() = std::numeric_limits<double>::quiet_NaN();
  test::AllocationCounter::start();
  for (std::uint64_t k = 1; k < 30; ++k) {
    singular.compute(k, q_, qd_, k % 3 ? Contacts::Fresh : Contacts::None, r);
    core.setTarget(k % 2 ? bad : good);
    core.compute(k, q_, qd_, Contacts::Fresh, r);
  }
  EXPECT_EQ(test::AllocationCounter::stop(), 0);
  EXPECT_EQ(singular.faults().inertia_cycles, 30U);
  EXPECT_EQ(core.faults().impedance_cycles, 15U);  // k = 1, 3, ..., 29
}

// ---- ContactIntake: which report is used for which state ----------------------------------

class ContactIntakeTest : public ControllerCoreTest {
 protected:
  PairsOffer offer(ContactIntake& in, std::uint64_t session, std::uint64_t seq,
                   double distance = 0.07) {
    std::vector<ContactPair> p = pairs_;
    p[0].distance = distance;
    p[0].body_a = p[0].body_b = -7;  // filled in by the intake from the model
    return in.offer({session, seq}, 1, std::span<const ContactPair>(p), 0.15, 0.15, 0);
  }
  Contacts contactsFor(ContactIntake& in, std::uint64_t session, std::uint64_t seq) {
    in.beginState({session, seq});
    ContactReport r;
    return in.select(r);
  }
};

TEST_F(ContactIntakeTest, FreshIsThisStatesAgedWithinMaxAgeElseNone) {
  ContactIntake in(robot_.model, 5, 400'000);
  EXPECT_EQ(contactsFor(in, 1, 10), Contacts::None);  // nothing held yet
  EXPECT_EQ(offer(in, 1, 10), PairsOffer::Taken);
  ContactReport r;
  EXPECT_EQ(in.select(r), Contacts::Fresh);
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_EQ(r.pairs[0].distance, 0.07);
  EXPECT_EQ(r.reporting_distance, 0.15);
  EXPECT_EQ(contactsFor(in, 1, 11), Contacts::Aged);
  EXPECT_EQ(contactsFor(in, 1, 15), Contacts::Aged);  // 5 states old: still usable
  EXPECT_EQ(contactsFor(in, 1, 16), Contacts::None);  // 6: too old
  EXPECT_EQ(contactsFor(in, 1, 9), Contacts::None);   // pairs of a later state than this one
}

TEST_F(ContactIntakeTest, MaxAgeZeroAcceptsOnlyThePairsOfTheState) {
  ContactIntake in(robot_.model, 0, 0);
  offer(in, 1, 3);
  EXPECT_EQ(contactsFor(in, 1, 3), Contacts::Fresh);
  EXPECT_EQ(contactsFor(in, 1, 4), Contacts::None);
}

TEST_F(ContactIntakeTest, WithinASessionTheNewestReportIsHeld) {
  ContactIntake in(robot_.model, 5, 0);
  in.beginState({1, 20});
  EXPECT_EQ(offer(in, 1, 20, 0.06), PairsOffer::Taken);
  EXPECT_EQ(offer(in, 1, 19, 0.05), PairsOffer::Superseded);  // older: late delivery
  EXPECT_EQ(offer(in, 1, 20, 0.04), PairsOffer::Taken);       // the same state again: the later one
  ContactReport r;
  ASSERT_EQ(in.select(r), Contacts::Fresh);
  EXPECT_EQ(r.pairs[0].distance, 0.04);
}

TEST_F(ContactIntakeTest, ANewBridgeSessionDropsTheOldSessionsPairs) {
  ContactIntake in(robot_.model, 5, 0);
  EXPECT_FALSE(in.beginState({1, 500}));  // the first state: no restart
  offer(in, 1, 500);
  EXPECT_TRUE(in.beginState({2, 0}));  // the bridge restarted: seq back to 0
  ContactReport r;
  EXPECT_EQ(in.select(r),
            Contacts::None);  // pairs of state 500 of the old session: not for state 0
  EXPECT_FALSE(in.haveCurrent());
  EXPECT_EQ(offer(in, 2, 0),
            PairsOffer::Taken);  // the current session replaces the old one's, seq smaller
  EXPECT_EQ(in.select(r), Contacts::Fresh);
  EXPECT_EQ(offer(in, 1, 501), PairsOffer::Superseded);  // the old session is gone for good
  EXPECT_EQ(offer(in, 3, 7), PairsOffer::Superseded);    // a session no state came from
  EXPECT_EQ(in.select(r), Contacts::Fresh);
}

TEST_F(ContactIntakeTest, TheFirstReportIsHeldWhateverItsSession) {
  ContactIntake in(robot_.model, 5, 0);
  EXPECT_EQ(offer(in, 9, 4), PairsOffer::Taken);  // before any state
  EXPECT_EQ(contactsFor(in, 9, 4), Contacts::Fresh);
  ContactIntake other(robot_.model, 5, 0);
  offer(other, 9, 4);
  EXPECT_EQ(contactsFor(other, 8, 4), Contacts::None);  // held, but not of the state's session
}

TEST_F(ContactIntakeTest, InvalidReportsAreDroppedCountedAndKeepTheHeldOne) {
  ContactIntake in(robot_.model, 5, 0);
  in.beginState({1, 1});
  offer(in, 1, 1, 0.06);
  auto expectInvalid = [&](auto mutate, const char* what) {
    std::vector<ContactPair> p = pairs_;
    std::uint32_t n = 1;
    double reporting = 0.15, cutoff = 0.15;
    mutate(p, n, reporting, cutoff);
    EXPECT_EQ(in.offer({1, 2}, n, std::span<const ContactPair>(p), reporting, cutoff, 0),
              PairsOffer::Invalid)
        << what;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  expectInvalid([](auto&, std::uint32_t& n, double&, double&) { n = 2; },
                "count beyond the pairs given");
  expectInvalid([&](auto& p, std::uint32_t& n, double&, double&) { p.resize(65, p[0]), n = 65; },
                "count beyond msg::MAX_PAIRS");
  expectInvalid([&](auto&, std::uint32_t&, double& r, double&) { r = nan; },
                "reporting distance NaN");
  expectInvalid([&](auto&, std::uint32_t&, double&, double& c) { c = inf; }, "cutoff distance Inf");
  expectInvalid([&](auto& p, std::uint32_t&, double&, double&) { p[0].link_a = -1; },
                "negative link");
  expectInvalid([&](auto& p, std::uint32_t&, double&,
                    double&) { p[0].link_b = static_cast<int>(robot_.model.links.size()); },
                "link beyond the model");
  expectInvalid([&](auto& p, std::uint32_t&, double&, double&) { p[0].distance = nan; },
                "distance NaN");
  expectInvalid([&](auto& p, std::uint32_t&, double&, double&) { p[0].point_a.x() = inf; },
                "point_a Inf");
  expectInvalid([&](auto& p, std::uint32_t&, double&, double&) { p[0].point_b.y() = nan; },
                "point_b NaN");
  expectInvalid([&](auto& p, std::uint32_t&, double&, double&) { p[0].normal.z() = nan; },
                "normal NaN");
  EXPECT_EQ(in.invalid(), 10u);
  in.beginState({1, 2});
  ContactReport r;
  ASSERT_EQ(in.select(r), Contacts::Aged);  // the held report of state 1 is still the one used
  EXPECT_EQ(r.pairs[0].distance, 0.06);
}

TEST_F(ContactIntakeTest, AReportFarAheadOfTheNewestStateIsInvalidAndLocksNothingOut) {
  ContactIntake in(robot_.model, 5, 0);
  in.beginState({1, 10});
  const std::uint64_t far = std::uint64_t{1} << 62;
  // Five reports of the session with seq 2^62 (what locked the lower tasks until the bridge
  // restarted), and one just beyond the lead.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(offer(in, 1, far), PairsOffer::Invalid);
  EXPECT_EQ(offer(in, 1, 10 + ContactIntake::kMaxLead + 1), PairsOffer::Invalid);
  EXPECT_EQ(in.futureSeq(), 6u);
  EXPECT_EQ(in.invalid(), 6u);
  // The true report of the state is held and used, and one within the lead is taken.
  EXPECT_EQ(offer(in, 1, 10), PairsOffer::Taken);
  EXPECT_EQ(contactsFor(in, 1, 10), Contacts::Fresh);
  EXPECT_EQ(offer(in, 1, 10 + ContactIntake::kMaxLead), PairsOffer::Taken);
  EXPECT_EQ(contactsFor(in, 1, 10 + ContactIntake::kMaxLead), Contacts::Fresh);
  // Another session's seq is not compared with this session's states (a restarted bridge).
  EXPECT_EQ(offer(in, 2, far), PairsOffer::Superseded);
  EXPECT_EQ(in.futureSeq(), 6u);
}

TEST_F(ContactIntakeTest, AFutureReportHeldBeforeTheFirstStateDoesNotLockOut) {
  ContactIntake in(robot_.model, 5, 0);
  EXPECT_EQ(offer(in, 1, std::uint64_t{1} << 62), PairsOffer::Taken);  // no state to compare yet
  EXPECT_EQ(contactsFor(in, 1, 5), Contacts::None);
  EXPECT_EQ(offer(in, 1, 5), PairsOffer::Taken);  // the true report replaces it
  ContactReport r;
  EXPECT_EQ(in.select(r), Contacts::Fresh);
}

TEST_F(ContactIntakeTest, PairsTheVolumesRuleOutAreInvalid) {
  // The fixture's pair: two spheres at the hands' link origins, r_a + r_b = radius.
  const double gap = (pairs_[0].point_b - pairs_[0].point_a).norm();
  const double r_each = 0.5 * (gap - pairs_[0].distance);
  std::vector<VolumeReach> volumes(3);
  volumes[0] = {pairs_[0].link_a, Eigen::Vector3d::Zero(), r_each, r_each};
  volumes[1] = {pairs_[0].link_b, Eigen::Vector3d::Zero(), r_each, r_each};
  volumes[2] = {pairs_[0].link_b, Eigen::Vector3d(0.0, 0.0, 0.1), 0.05, 0.01};  // a capsule-like
  ContactIntake in(robot_.model, 5, 0);
  in.setVolumes(volumes);
  in.beginState({1, 1});
  std::vector<ContactPair> good = pairs_;
  good[0].volume_a = 0;
  good[0].volume_b = 1;
  ASSERT_EQ(in.offer({1, 1}, 1, std::span<const ContactPair>(good), 0.15, 0.15, 0),
            PairsOffer::Taken);
  // The deepest overlap the volumes allow is accepted.
  good[0].distance = -2.0 * r_each;
  EXPECT_EQ(in.offer({1, 1}, 1, std::span<const ContactPair>(good), 0.15, 0.15, 0),
            PairsOffer::Taken);
  auto expectImplausible = [&](auto mutate, const char* what) {
    std::vector<ContactPair> p = good;
    p[0].distance = 0.07;
    mutate(p[0]);
    EXPECT_EQ(in.offer({1, 2}, 1, std::span<const ContactPair>(p), 0.15, 0.15, 0),
              PairsOffer::Invalid)
        << what;
  };
  expectImplausible([](ContactPair& c) { c.distance = -10.0; }, "distance -10 m");
  expectImplausible([&](ContactPair& c) { c.distance = -2.0 * r_each - 1e-4; },
                    "distance just below -(r_a + r_b)");
  expectImplausible([](ContactPair& c) { c.volume_a = -1; }, "negative volume id");
  expectImplausible([](ContactPair& c) { c.volume_b = 3; }, "volume id beyond the model");
  expectImplausible([](ContactPair& c) { c.volume_a = 1; }, "volume of another link");
  expectImplausible([&](ContactPair& c) { c.point_a_link = Eigen::Vector3d(r_each + 1e-3, 0, 0); },
                    "point_a outside its volume's reach");
  expectImplausible([](ContactPair& c) { c.point_b_link.z() = -2.0; },
                    "point_b outside its volume's reach");
  expectImplausible(
      [&](ContactPair& c) {
        c.volume_b = 2;
        c.point_b_link = Eigen::Vector3d(0.0, 0.0, 0.1);
        c.distance = -(r_each + 0.01) - 1e-4;
      },
      "below -(depth_a + depth_b) of a thin volume");
  EXPECT_EQ(in.implausible(), 8u);
  EXPECT_EQ(in.invalid(), 8u);
  in.beginState({1, 2});
  ContactReport rep;
  ASSERT_EQ(in.select(rep), Contacts::Aged);  // still the held report of state 1
  EXPECT_EQ(rep.pairs[0].distance, -2.0 * r_each);
  // Within the thin volume's reach and depth: accepted.
  std::vector<ContactPair> thin = good;
  thin[0].volume_b = 2;
  thin[0].point_b_link = Eigen::Vector3d(0.0, 0.04, 0.1);
  thin[0].distance = -(r_each + 0.01);
  EXPECT_EQ(in.offer({1, 2}, 1, std::span<const ContactPair>(thin), 0.15, 0.15, 0),
            PairsOffer::Taken);
}

TEST_F(ContactIntakeTest, BodiesComeFromTheModelAndAnEmptyReportIsData) {
  ContactIntake in(robot_.model, 5, 0);
  in.beginState({1, 1});
  offer(in, 1, 1);
  ContactReport r;
  ASSERT_EQ(in.select(r), Contacts::Fresh);
  EXPECT_EQ(r.pairs[0].body_a, robot_.model.links[static_cast<std::size_t>(pairs_[0].link_a)].body);
  EXPECT_EQ(r.pairs[0].body_b, robot_.model.links[static_cast<std::size_t>(pairs_[0].link_b)].body);
  // No pair in range is a report too: Fresh with zero pairs, not None.
  EXPECT_EQ(in.offer({1, 2}, 0, {}, 0.15, 0.15, 0), PairsOffer::Taken);
  EXPECT_EQ(contactsFor(in, 1, 2), Contacts::Fresh);
}

TEST_F(ContactIntakeTest, TheWaitEndsWithThePairsOfTheStateOrTheBudget) {
  ContactIntake in(robot_.model, 5, 400'000);
  in.beginState({1, 10});
  EXPECT_EQ(in.waitLeft(1'000'000, 1'000'000), 400'000);
  EXPECT_EQ(in.waitLeft(1'000'000, 1'300'000), 100'000);
  EXPECT_EQ(in.waitLeft(1'000'000, 1'400'000), 0);  // budget spent: go on with what is held
  EXPECT_EQ(in.waitLeft(1'000'000, 9'000'000), 0);
  offer(in, 1, 9);  // an older state's pairs do not end the wait
  EXPECT_FALSE(in.haveCurrent());
  EXPECT_EQ(in.waitLeft(1'000'000, 1'100'000), 300'000);
  offer(in, 1, 11);  // a newer state's pairs do (they will not come for this one)
  EXPECT_TRUE(in.haveCurrent());
  EXPECT_FALSE(in.haveExact());
  EXPECT_EQ(in.waitLeft(1'000'000, 1'100'000), 0);
  ContactIntake lockstep(robot_.model, 5, ContactIntake::kLockstepBudgetNs);
  lockstep.beginState({1, 0});
  EXPECT_EQ(lockstep.waitLeft(0, 1'999'999'999), 1);
  offer(lockstep, 1, 0);
  EXPECT_TRUE(lockstep.haveExact());
  EXPECT_EQ(lockstep.waitLeft(0, 0), 0);
}

TEST_F(ContactIntakeTest, NegativeAgeOrBudgetIsRefused) {
  EXPECT_THROW(ContactIntake(robot_.model, -1, 0), std::invalid_argument);
  EXPECT_THROW(ContactIntake(robot_.model, 0, -1), std::invalid_argument);
}

TEST_F(ContactIntakeTest, OfferAndSelectAllocateNothing) {
  ContactIntake in(robot_.model, 5, 0);
  std::vector<ContactPair> p(64, pairs_[0]);
  in.beginState({1, 0});
  in.offer({1, 0}, 64, std::span<const ContactPair>(p), 0.15, 0.15, 0);
  ContactReport r;
  test::AllocationCounter::start();
  for (std::uint64_t k = 1; k < 50; ++k) {
    in.beginState({1, k});
    in.offer({1, k}, static_cast<std::uint32_t>(1 + k % 64), std::span<const ContactPair>(p), 0.15,
             0.15, 0);
    in.select(r);
  }
  EXPECT_EQ(test::AllocationCounter::stop(), 0);
}

}  // namespace
}  // namespace tauguard::controller

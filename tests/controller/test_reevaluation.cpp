// Issue 12 §1: the controller re-evaluates every reported pair at the current state with the
// collision model (services/collision/pair_geometry.hpp), the report reach is sized from the
// closest approach within the maximum age, and the pipelined form uses state k-1's report.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "collision_server/distance_query.hpp"
#include "controller/collision_torque.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "services/collision/collision_model.hpp"
#include "services/collision/pair_geometry.hpp"
#include "services/model/kinematics.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/config_error.hpp"

namespace tauguard::controller {
namespace {

const std::string kScene = std::string(TAUGUARD_SOURCE_DIR) + "/config/scenes/exp2.yaml";

class Reevaluation : public ::testing::Test {
 protected:
  Reevaluation()
      : setup_(collision::loadRobot("justin19")),
        scene_(loadScene(kScene, setup_.model.nv)),
        config_(loadConfigFile(scene_.controller_config)),
        data_(setup_.model, setup_.collision) {
    q0_ = Eigen::Map<const Eigen::VectorXd>(scene_.q0.data(), setup_.model.nv);
  }
  const model::Model& m() const { return setup_.model; }
  /// A configuration near q0 with its hands close: several pairs in the report.
  Eigen::VectorXd nearConfiguration(std::mt19937& rng, double spread) const {
    std::uniform_real_distribution<double> u(-spread, spread);
    Eigen::VectorXd q = q0_;
    for (int k = 0; k < m().nv; ++k) {
      const auto& j = m().joints[static_cast<std::size_t>(k)];
      q[k] = std::clamp(q[k] + u(rng), j.lower, j.upper);
    }
    return q;
  }
  ContactReport asReport(const collision::DistanceReport& r) const {
    return {std::span<const ContactPair>(r.pairs.data(), static_cast<std::size_t>(r.num_pairs)),
            r.reporting_distance, r.cutoff_distance, r.overflow};
  }
  collision::RobotSetup setup_;
  Scene scene_;
  Config config_;
  collision::CollisionData data_;
  Eigen::VectorXd q0_;
};

/// The signed distance of a volume pair at q, from FCL (the independent reference).
double fclDistance(const collision::RobotSetup& s, const Eigen::VectorXd& q, int a, int b) {
  model::Data kin(s.model);
  model::forwardKinematics(s.model, kin, q);
  collision::PlacedVolume pa, pb;
  collision::placeModelVolume(s.collision, kin, a, pa);
  collision::placeModelVolume(s.collision, kin, b, pb);
  return collision::fclVolumeDistance(pa, s.collision.fcl[static_cast<std::size_t>(a)], pb,
                                      s.collision.fcl[static_cast<std::size_t>(b)])
      .distance;
}

TEST_F(Reevaluation, APairWhoseVolumesMovedGetsTheCurrentDistanceAgreeingWithFcl) {
  std::mt19937 rng(12);
  const Eigen::VectorXd qd = Eigen::VectorXd::Zero(m().nv);
  int pairs_checked = 0;
  double largest_move = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q_s = nearConfiguration(rng, 0.3);
    // q_k: 5 ms later at 1 rad/s per joint in a random direction (what the maximum age allows).
    Eigen::VectorXd q_k = q_s;
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < m().nv; ++k) q_k[k] += 0.005 * u(rng);
    const collision::DistanceReport report =
        collision::computeDistances(m(), setup_.collision, data_, q_s);
    if (report.num_pairs == 0) continue;
    ControllerCore core(m(), config_, &scene_, 0.001, 2.0, &setup_.collision);
    core.compute(5, q_k, qd, Contacts::Aged, asReport(report));
    ASSERT_EQ(core.contacts(), Contacts::Aged);
    const auto now = core.evaluatedPairs();
    ASSERT_EQ(now.size(), static_cast<std::size_t>(report.num_pairs));
    for (std::size_t i = 0; i < now.size(); ++i) {
      const ContactPair& was = report.pairs[i];
      const ContactPair& is = now[i];
      ASSERT_EQ(is.volume_a, was.volume_a);
      ASSERT_EQ(is.volume_b, was.volume_b);
      // The current distance, not the reported one: FCL at q_k (GJK/EPA, its own tolerance).
      EXPECT_NEAR(is.distance, fclDistance(setup_, q_k, is.volume_a, is.volume_b), 2e-5)
          << "pair " << i << " trial " << trial;
      largest_move = std::max(largest_move, std::abs(is.distance - was.distance));
      // Witness points at q_k: x_b - x_a = d e, and the points sit on the volumes' links.
      EXPECT_LE((is.point_b - is.point_a - is.distance * is.normal).norm(), 1e-12);
      model::Data kin(m());
      model::forwardKinematics(m(), kin, q_k);
      EXPECT_LE((model::pointPosition(m(), kin, is.link_a, is.point_a_link) - is.point_a).norm(),
                1e-12);
      EXPECT_LE((model::pointPosition(m(), kin, is.link_b, is.point_b_link) - is.point_b).norm(),
                1e-12);
      ++pairs_checked;
    }
    // The law used the re-evaluated distances (plus the truncation shift, 0 unless more pairs
    // than max_pairs were in the report).
    for (int p = 0; p < core.law().n_pairs; ++p) {
      const PairStatus& st = core.law().pairs[static_cast<std::size_t>(p)];
      const ContactPair& used = core.usedPair(static_cast<std::size_t>(st.input_index));
      EXPECT_EQ(st.distance, used.distance);
      const auto it = std::find_if(now.begin(), now.end(), [&](const ContactPair& c) {
        return c.volume_a == used.volume_a && c.volume_b == used.volume_b;
      });
      ASSERT_NE(it, now.end());
      EXPECT_EQ(used.distance, it->distance + core.truncationShift());
    }
  }
  EXPECT_GT(pairs_checked, 40);
  EXPECT_GT(largest_move, 1e-3) << "the volumes hardly moved: the test would not tell";
}

TEST_F(Reevaluation, TheReportOfTheStateItselfIsReproducedBitForBit) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = nearConfiguration(rng, 0.3);
    const collision::DistanceReport report =
        collision::computeDistances(m(), setup_.collision, data_, q);
    ControllerCore core(m(), config_, &scene_, 0.001, 2.0, &setup_.collision);
    core.compute(0, q, Eigen::VectorXd::Zero(m().nv), Contacts::Fresh, asReport(report));
    const auto now = core.evaluatedPairs();
    ASSERT_EQ(now.size(), static_cast<std::size_t>(report.num_pairs));
    for (std::size_t i = 0; i < now.size(); ++i) {
      EXPECT_EQ(now[i].distance, report.pairs[i].distance);
      EXPECT_EQ(now[i].point_a, report.pairs[i].point_a);
      EXPECT_EQ(now[i].point_b, report.pairs[i].point_b);
      EXPECT_EQ(now[i].normal, report.pairs[i].normal);
      EXPECT_EQ(now[i].point_a_link, report.pairs[i].point_a_link);
      EXPECT_EQ(now[i].body_a, report.pairs[i].body_a);
    }
  }
}

TEST_F(Reevaluation, PairJacobianAtQkMatchesFiniteDifferencesOfTheDistance) {
  std::mt19937 rng(5);
  const collision::PairEvaluator eval(setup_.collision);
  Eigen::RowVectorXd J_i(m().nv), J_j(m().nv);
  int checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q_s = nearConfiguration(rng, 0.3);
    const collision::DistanceReport report =
        collision::computeDistances(m(), setup_.collision, data_, q_s);
    Eigen::VectorXd q_k = q_s;
    q_k.array() += 0.004;
    ControllerCore core(m(), config_, &scene_, 0.001, 2.0, &setup_.collision);
    core.compute(3, q_k, Eigen::VectorXd::Zero(m().nv), Contacts::Aged, asReport(report));
    model::Data kin(m());
    model::forwardKinematics(m(), kin, q_k);
    for (const ContactPair& p : core.evaluatedPairs()) {
      pairJacobians(m(), kin, p, J_i, J_j);  // the law's rows (6), (16) from the re-evaluated pair
      const Eigen::RowVectorXd J = J_j - J_i;
      // d(q) along each joint, central differences, through the same evaluator.
      for (int k = 0; k < m().nv; ++k) {
        const double h = 1e-6;
        auto dAt = [&](double dq) {
          Eigen::VectorXd q = q_k;
          q[k] += dq;
          model::Data kq(m());
          model::forwardKinematics(m(), kq, q);
          ContactPair c = p;
          EXPECT_TRUE(eval.evaluate(kq, c));
          return c.distance;
        };
        const double fd = (dAt(h) - dAt(-h)) / (2 * h);
        EXPECT_NEAR(J[k], fd, 1e-5 * (1 + std::abs(fd)))
            << "pair " << p.volume_a << "-" << p.volume_b << " joint " << k;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST_F(Reevaluation, AReportNamingPairsTheModelDoesNotCheckIsNotUsed) {
  const Eigen::VectorXd q = q0_;
  const collision::DistanceReport report =
      collision::computeDistances(m(), setup_.collision, data_, q);
  ASSERT_GT(report.num_pairs, 0);
  collision::DistanceReport bad = report;
  bad.pairs[0].volume_b = bad.pairs[0].volume_a;  // a volume against itself: never checked
  ControllerCore core(m(), config_, &scene_, 0.001, 2.0, &setup_.collision);
  core.compute(0, q, Eigen::VectorXd::Zero(m().nv), Contacts::Fresh, asReport(bad));
  EXPECT_EQ(core.contacts(), Contacts::None);
  EXPECT_EQ(core.rejectedReports(), 1u);
  bad = report;
  bad.pairs[0].link_a = bad.pairs[0].link_b;  // the volumes are not on the links it names
  core.compute(1, q, Eigen::VectorXd::Zero(m().nv), Contacts::Fresh, asReport(bad));
  EXPECT_EQ(core.contacts(), Contacts::None);
  EXPECT_EQ(core.rejectedReports(), 2u);
  core.compute(2, q, Eigen::VectorXd::Zero(m().nv), Contacts::Fresh, asReport(report));
  EXPECT_EQ(core.contacts(), Contacts::Fresh);
}

TEST_F(Reevaluation, ComputeWithReevaluationAllocatesNothing) {
  const collision::DistanceReport report =
      collision::computeDistances(m(), setup_.collision, data_, q0_);
  ControllerCore core(m(), config_, &scene_, 0.001, 2.0, &setup_.collision);
  const Eigen::VectorXd qd = Eigen::VectorXd::Constant(m().nv, 0.05);
  core.compute(0, q0_, qd, Contacts::Fresh, asReport(report));  // anchors the scene
  Eigen::VectorXd q = q0_;
  test::AllocationCounter::start();
  for (std::uint64_t k = 1; k < 20; ++k) {
    q.array() += 1e-4;
    core.compute(k, q, qd, Contacts::Aged, asReport(report));
  }
  EXPECT_EQ(test::AllocationCounter::stop(), 0);
}

// ---- Reach sizing ------------------------------------------------------------------------

TEST_F(Reevaluation, ApproachSpeedBoundsEveryPairsRateAtTheVelocityLimits) {
  const std::vector<double> w = collision::urdfVelocityLimits(m());
  const double bound = collision::maxApproachSpeed(m(), setup_.collision, w);
  ASSERT_TRUE(std::isfinite(bound));
  ASSERT_GT(bound, 0.0);
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> sign(0, 1);
  const collision::PairEvaluator eval(setup_.collision);
  double fastest = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = nearConfiguration(rng, 0.8);
    Eigen::VectorXd qd(m().nv);  // a corner of the velocity box: every joint at its limit
    for (int k = 0; k < m().nv; ++k) qd[k] = (sign(rng) ? 1 : -1) * w[static_cast<std::size_t>(k)];
    const double h = 1e-6;
    model::Data k0(m()), k1(m());
    model::forwardKinematics(m(), k0, q - h * qd);
    model::forwardKinematics(m(), k1, q + h * qd);
    for (const collision::VolumePair& vp : setup_.collision.pairs) {
      ContactPair c;
      c.volume_a = vp.a;
      c.volume_b = vp.b;
      c.link_a = setup_.collision.volumes[static_cast<std::size_t>(vp.a)].link;
      c.link_b = setup_.collision.volumes[static_cast<std::size_t>(vp.b)].link;
      ContactPair c1 = c;
      ASSERT_TRUE(eval.evaluate(k0, c));
      ASSERT_TRUE(eval.evaluate(k1, c1));
      const double rate = std::abs(c1.distance - c.distance) / (2 * h);
      EXPECT_LE(rate, bound * (1 + 1e-6)) << "pair " << vp.a << "-" << vp.b;
      fastest = std::max(fastest, rate);
    }
  }
  // A bound, not a guess far above every motion: within a factor of the fastest sampled rate.
  EXPECT_GT(fastest, bound / 10) << "bound " << bound << " m/s, fastest sampled " << fastest;
  std::printf("approach speed bound %.3f m/s, fastest sampled pair rate %.3f m/s\n", bound,
              fastest);
}

TEST_F(Reevaluation, ReachSizingRejectsAReportReachTooShortForTheMaximumAge) {
  ReportReach r;
  r.law_reach = reachDistance(config_);
  r.reporting = r.law_reach + 0.02;
  r.approach_speed = 3.0;
  r.period = 0.001;
  r.max_age = 6;  // 18 mm: covered
  EXPECT_TRUE(r.covers());
  EXPECT_NO_THROW(checkReportReach(r, "robot.collision.yaml"));
  r.max_age = 7;  // 21 mm > 20 mm
  EXPECT_FALSE(r.covers());
  tauguard::test::expectConfigError([&] { checkReportReach(r, "robot.collision.yaml"); },
                                    "robot.collision.yaml", 0, "reporting.margin",
                                    "the report reaches");
  try {
    checkReportReach(r, "robot.collision.yaml");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--max-contact-age to 6"), std::string::npos) << e.what();
  }
}

TEST_F(Reevaluation, TheDefaultSetUpPassesTheReachCheck) {
  // What `tauguard_controller --robot config/robots/justin19.urdf` checks at start-up with
  // config/controller.yaml, the default maximum age and the 1 ms period.
  const Config defaults =
      loadConfigFile(std::string(TAUGUARD_SOURCE_DIR) + "/config/controller.yaml");
  for (const std::string robot : {"justin19", "justin_hands"}) {
    const collision::RobotSetup s = collision::loadRobot(robot);
    ReportReach r;
    r.law_reach = reachDistance(defaults);
    r.reporting = s.collision.options.reportingDistance();
    r.approach_speed =
        collision::maxApproachSpeed(s.model, s.collision, collision::urdfVelocityLimits(s.model));
    r.max_age = kDefaultMaxContactAge;
    r.period = 0.001;
    r.environment_reach = reachDistance(defaults, PairClass::Environment);
    r.environment_robot_speed = collision::maxEnvironmentApproachSpeed(
        s.model, s.collision, collision::urdfVelocityLimits(s.model));
    r.obstacle_speed = defaults.environment.max_obstacle_speed;
    EXPECT_NO_THROW(checkReportReach(r, s.collision.source)) << robot;
    std::printf(
        "%s: report reach %.3f m >= self %.3f m (max(d0, z2) %.3f + %d x 1 ms x %.3f m/s), "
        "environment %.3f m (%.3f + %d x 1 ms x (%.3f + %.3f) m/s)\n",
        robot.c_str(), r.reporting, r.neededSelf(), r.law_reach, r.max_age, r.approach_speed,
        r.neededEnvironment(), r.environment_reach, r.max_age, r.environment_robot_speed,
        r.obstacle_speed);
  }
}

// ---- Report reach with moving obstacles (issue 14, docs/obstacles.md) ------------------

TEST_F(Reevaluation, EnvironmentApproachSpeedBoundsTheRateOfEveryRobotObstaclePair) {
  // |d'| of a robot-obstacle pair <= the robot side's bound + obstacleSpeed(o): sampled with
  // every joint at a corner of the velocity box and obstacles moving and turning, d from the
  // collision engine at q -/+ h qd and the obstacle moved by -/+ h.
  const std::vector<double> w = collision::urdfVelocityLimits(m());
  const collision::CollisionModel& cm = setup_.collision;
  const double robot = collision::maxEnvironmentApproachSpeed(m(), cm, w);
  ASSERT_GT(robot, 0.0);
  // The robot side alone bounds one volume's points over its whole chain: at least the self
  // pairs' bound of one side, so never below half the pair bound.
  EXPECT_GE(robot, 0.5 * collision::maxApproachSpeed(m(), cm, w));
  std::mt19937 rng(14);
  std::uniform_int_distribution<int> sign(0, 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_ratio = 0, fastest = 0;
  int sampled = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd q = nearConfiguration(rng, 0.8);
    Eigen::VectorXd qd(m().nv);
    for (int k = 0; k < m().nv; ++k) qd[k] = (sign(rng) ? 1 : -1) * w[static_cast<std::size_t>(k)];
    collision::Obstacle o;
    o.shape = static_cast<collision::ObstacleShape>(trial % 2 == 0 ? 0 : (trial % 4 == 1 ? 1 : 3));
    o.radius = 0.05;
    o.half_length = 0.2;
    o.half_extents = collision::Vec3(0.3, 0.2, 0.0);
    o.oMo.p = collision::Vec3(0.5 + 0.3 * u(rng), 0.4 * u(rng), 1.0 + 0.3 * u(rng));
    o.oMo.R = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
    o.v = collision::Vec3(u(rng), u(rng), u(rng));
    o.w = 3.0 * collision::Vec3(u(rng), u(rng), u(rng));
    const double bound = robot + collision::obstacleSpeed(o);
    const double h = 1e-6;
    model::Data k0(m()), k1(m());
    model::forwardKinematics(m(), k0, q - h * qd);
    model::forwardKinematics(m(), k1, q + h * qd);
    collision::PlacedObstacle p0, p1;
    collision::placeObstacle(o.advanced(-h), p0);
    collision::placeObstacle(o.advanced(h), p1);
    for (int v : cm.environment_volumes) {
      ContactPair c;
      c.volume_a = v;
      c.link_a = cm.volumes[static_cast<std::size_t>(v)].link;
      ContactPair c1 = c;
      ASSERT_TRUE(collision::evaluateEnvironmentPair(cm, k0, p0, 1, c));
      ASSERT_TRUE(collision::evaluateEnvironmentPair(cm, k1, p1, 1, c1));
      const double rate = std::abs(c1.distance - c.distance) / (2 * h);
      EXPECT_LE(rate, bound * (1 + 1e-6)) << "volume " << v << ", trial " << trial;
      worst_ratio = std::max(worst_ratio, rate / bound);
      fastest = std::max(fastest, rate);
      ++sampled;
    }
  }
  EXPECT_GT(worst_ratio, 0.1) << "a bound far above every sampled rate";
  std::printf(
      "robot side of robot-obstacle pairs: bound %.3f m/s; %d pairs sampled, fastest %.3f m/s, "
      "largest rate / (robot + obstacle bound) %.3f\n",
      robot, sampled, fastest, worst_ratio);
}

TEST_F(Reevaluation, ReachSizingAddsTheObstacleSpeedForEnvironmentPairs) {
  ReportReach r;
  r.law_reach = 0.13;
  r.approach_speed = 20.0;
  r.max_age = 2;
  r.period = 0.001;
  r.environment_reach = 0.12;
  r.environment_robot_speed = 25.0;
  r.obstacle_speed = 2.0;
  // Self: 0.13 + 20 x 2 ms = 0.170; environment: 0.12 + (25 + 2) x 2 ms = 0.174.
  EXPECT_NEAR(r.neededSelf(), 0.170, 1e-15);
  EXPECT_NEAR(r.neededEnvironment(), 0.174, 1e-15);
  EXPECT_NEAR(r.needed(), 0.174, 1e-15);
  r.reporting = 0.174;
  EXPECT_TRUE(r.covers());
  EXPECT_NO_THROW(checkReportReach(r, "robot.collision.yaml"));
  // 1 m/s more of the obstacles: 2 mm more needed than the report reaches.
  r.obstacle_speed = 3.0;
  EXPECT_FALSE(r.covers());
  tauguard::test::expectConfigError([&] { checkReportReach(r, "robot.collision.yaml"); },
                                    "robot.collision.yaml", 0, "reporting.margin",
                                    "of the environment class");
  try {
    checkReportReach(r, "robot.collision.yaml");
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("environment.max_obstacle_speed"), std::string::npos) << what;
    // The largest age both classes cover: floor(0.054 / (28 m/s x 1 ms)) = 1.
    EXPECT_NE(what.find("--max-contact-age to 1"), std::string::npos) << what;
    EXPECT_NE(what.find("0.002"), std::string::npos) << what;  // the margin missing
  }
  // Without the environment class (no environment volumes) only the self pairs count.
  ReportReach self = r;
  self.environment_reach = self.environment_robot_speed = self.obstacle_speed = 0.0;
  EXPECT_TRUE(self.covers());
}

TEST_F(Reevaluation, TheMaxObstacleSpeedParameterIsValidated) {
  const std::string base = std::string(TAUGUARD_SOURCE_DIR) + "/config/controller.yaml";
  EXPECT_EQ(loadConfigFile(base).environment.max_obstacle_speed, 2.0);
  const std::string text =
      "collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 35}\n"
      "transition: {z1: 0.05, z2: 0.13}\n"
      "cartesian: {enabled: false}\n";
  EXPECT_EQ(loadConfigString(text, "c.yaml").environment.max_obstacle_speed, 2.0);
  const std::string env = "environment: {F_max: 30, d0: 0.1, zeta: 0.5, z1: 0.05, z2: 0.13, ";
  EXPECT_EQ(loadConfigString(text + env + "max_obstacle_speed: 0.5}\n", "c.yaml")
                .environment.max_obstacle_speed,
            0.5);
  tauguard::test::expectConfigError(
      [&] { loadConfigString(text + env + "max_obstacle_speed: -1}\n", "c.yaml"); }, "c.yaml", 4,
      "environment.max_obstacle_speed", "");
  tauguard::test::expectConfigError(
      [&] { loadConfigString(text + env + "max_obstacle_speed: .nan}\n", "c.yaml"); }, "c.yaml",
      4, "environment.max_obstacle_speed", "");
}

TEST_F(Reevaluation, ObstaclesFasterThanTheBoundAreCountedOncePerReport) {
  // obstacleSpeed against the sampled speed of the obstacle's core points (advanced(+-h)).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int shape = 0; shape < 4; ++shape) {
    collision::Obstacle o;
    o.shape = static_cast<collision::ObstacleShape>(shape);
    o.radius = 0.05;
    o.half_length = 0.3;
    o.half_extents = collision::Vec3(0.2, 0.1, 0.15);
    o.oMo.p = collision::Vec3(0.3, 0.1, 1.0);
    o.v = collision::Vec3(0.4, -0.2, 0.1);
    o.w = collision::Vec3(1.0, 2.0, -0.5);
    collision::PlacedObstacle a, b;
    const double h = 1e-6;
    collision::placeObstacle(o.advanced(-h), a);
    collision::placeObstacle(o.advanced(h), b);
    double fastest = 0;
    if (o.shape == collision::ObstacleShape::Box) {  // its corners
      for (int c = 0; c < 8; ++c) {
        const collision::Vec3 x((c & 1 ? 1 : -1) * o.half_extents.x(),
                                (c & 2 ? 1 : -1) * o.half_extents.y(),
                                (c & 4 ? 1 : -1) * o.half_extents.z());
        const collision::Obstacle oa = o.advanced(-h), ob = o.advanced(h);
        fastest = std::max(
            fastest, ((ob.oMo.R * x + ob.oMo.p) - (oa.oMo.R * x + oa.oMo.p)).norm() / (2 * h));
      }
    } else {
      for (int j = 0; j < a.placed.core.n; ++j)
        fastest = std::max(fastest, (b.placed.core.v[j] - a.placed.core.v[j]).norm() / (2 * h));
    }
    EXPECT_LE(fastest, collision::obstacleSpeed(o) * (1 + 1e-6)) << "shape " << shape;
    EXPECT_GE(fastest, 0.3 * collision::obstacleSpeed(o)) << "shape " << shape;
  }
  // The intake counts each over-speed obstacle once per report it takes.
  ContactIntake intake(m(), 2, 0);
  intake.setMaxObstacleSpeed(1.0);
  const collision::DistanceReport self =
      collision::computeDistances(m(), setup_.collision, data_, q0_);
  auto offer = [&](std::uint64_t seq, const std::vector<collision::Obstacle>& obstacles,
                   const std::vector<std::uint32_t>& ids) {
    std::vector<ContactPair> pairs(obstacles.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      pairs[i].cls = PairClass::Environment;
      pairs[i].volume_a = setup_.collision.environment_volumes[i];
      pairs[i].link_a =
          setup_.collision.volumes[static_cast<std::size_t>(pairs[i].volume_a)].link;
      pairs[i].distance = 0.1;
      pairs[i].normal = Eigen::Vector3d::UnitX();
      pairs[i].source_id = 77;
      pairs[i].obstacle_id = ids[i];
    }
    intake.beginState({1, seq});
    ASSERT_EQ(intake.offer({1, seq}, static_cast<std::uint32_t>(self.num_pairs),
                           std::span<const ContactPair>(self.pairs.data(),
                                                        static_cast<std::size_t>(self.num_pairs)),
                           self.reporting_distance, self.cutoff_distance,
                           static_cast<std::uint32_t>(self.overflow)),
              PairsOffer::Taken);
    ASSERT_TRUE(intake.offerEnvironment(pairs, obstacles, self.reporting_distance, 0));
  };
  collision::Obstacle slow, fast, turning;
  slow.radius = fast.radius = turning.radius = 0.05;
  slow.v = collision::Vec3(0.9, 0.0, 0.0);  // 0.9 m/s: under the bound
  fast.id = 2;
  fast.v = collision::Vec3(0.0, 1.2, 0.5);  // 1.3 m/s
  turning.id = 3;
  turning.shape = collision::ObstacleShape::Capsule;
  turning.half_length = 0.2;
  turning.v = collision::Vec3(0.5, 0.0, 0.0);
  turning.w = collision::Vec3(0.0, 0.0, 4.0);  // 0.5 + 4 x 0.2 = 1.3 m/s at its ends
  collision::Obstacle spinning_sphere = slow;   // a sphere turning moves no geometry
  spinning_sphere.id = 4;
  spinning_sphere.w = collision::Vec3(0.0, 0.0, 50.0);
  offer(0, {slow, spinning_sphere}, {1, 4});
  EXPECT_EQ(intake.overspeedObstacles(), 0u);
  EXPECT_EQ(intake.overspeedReports(), 0u);
  // Two pairs of the fast one, one of the turning capsule: two obstacles, one report.
  offer(1, {fast, slow, fast, turning}, {2, 1, 2, 3});
  EXPECT_EQ(intake.overspeedObstacles(), 2u);
  EXPECT_EQ(intake.overspeedReports(), 1u);
  EXPECT_EQ(intake.lastOverspeed().source_id, 77u);
  EXPECT_NEAR(intake.lastOverspeed().speed, 1.3, 1e-12);
  EXPECT_EQ(intake.lastOverspeed().obstacle_id, 2u);  // the first of the fastest
  offer(2, {turning}, {3});
  EXPECT_EQ(intake.overspeedObstacles(), 3u);
  EXPECT_EQ(intake.overspeedReports(), 2u);
  EXPECT_EQ(intake.lastOverspeed().obstacle_id, 3u);
  // Without a bound (the default) nothing is counted.
  ContactIntake unbounded(m(), 2, 0);
  EXPECT_EQ(unbounded.overspeedObstacles(), 0u);
}

// ---- The pipelined form's intake ---------------------------------------------------------

TEST_F(Reevaluation, PipelinedIntakeUsesTheReportOfTheStateBefore) {
  const collision::DistanceReport report =
      collision::computeDistances(m(), setup_.collision, data_, q0_);
  const std::span<const ContactPair> pairs(report.pairs.data(),
                                           static_cast<std::size_t>(report.num_pairs));
  ContactIntake in(m(), 5, ContactIntake::kLockstepBudgetNs, 1);
  ContactReport r;
  in.beginState({1, 0});
  in.offer({1, 0}, static_cast<std::uint32_t>(pairs.size()), pairs, 0.15, 0.15, 0);
  EXPECT_TRUE(in.haveExact());              // the wait ends with state 0's report ...
  EXPECT_EQ(in.select(r), Contacts::None);  // ... but state 0 has no report of an earlier state
  for (std::uint64_t k = 1; k < 5; ++k) {
    in.beginState({1, k});
    // Its own report arrives (before or after the state was taken: the same).
    in.offer({1, k}, static_cast<std::uint32_t>(pairs.size()), pairs, 0.15, 0.15 - 0.001 * k, 0);
    ASSERT_EQ(in.select(r), Contacts::Aged);
    EXPECT_EQ(in.selectedSeq(), k - 1);
    EXPECT_EQ(r.cutoff_distance, k == 1 ? 0.15 : 0.15 - 0.001 * (k - 1));
  }
  // A report older than the maximum age is not used: the lower tasks are locked.
  in.beginState({1, 11});
  EXPECT_EQ(in.select(r), Contacts::None);
  EXPECT_THROW(ContactIntake(m(), 0, 0, 1), std::invalid_argument);  // lag beyond the max age
}

TEST_F(Reevaluation, RealTimeUsesTheNewestReportOfAnEarlierStateAndNeverAnOlderThanMaxAge) {
  const collision::DistanceReport report =
      collision::computeDistances(m(), setup_.collision, data_, q0_);
  const std::span<const ContactPair> pairs(report.pairs.data(),
                                           static_cast<std::size_t>(report.num_pairs));
  ContactIntake in(m(), 3, 0);
  ContactReport r;
  in.offer({1, 10}, static_cast<std::uint32_t>(pairs.size()), pairs, 0.15, 0.15, 0);
  in.offer({1, 11}, static_cast<std::uint32_t>(pairs.size()), pairs, 0.15, 0.15, 0);
  in.beginState({1, 12});
  ASSERT_EQ(in.select(r), Contacts::Aged);
  EXPECT_EQ(in.selectedSeq(), 11u);
  in.beginState({1, 14});
  EXPECT_EQ(in.select(r), Contacts::Aged);  // 3 states old: still within the maximum age
  in.beginState({1, 15});
  EXPECT_EQ(in.select(r), Contacts::None);  // 4: too old
  // The core then locks the lower tasks, as before issue 12.
  ControllerCore core(m(), config_, &scene_, 0.001, 2.0, &setup_.collision);
  core.compute(15, q0_, Eigen::VectorXd::Zero(m().nv), in.select(r), r);
  EXPECT_EQ(core.contacts(), Contacts::None);
  EXPECT_EQ(core.law().n_pairs, 0);
}

}  // namespace
}  // namespace tauguard::controller

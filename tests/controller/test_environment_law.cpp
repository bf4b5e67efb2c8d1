// The environment class of the law (issue 14 §3): a moving obstacle with zeta = 0 returns the
// energy it exchanged with the field (conservative in the obstacle's frame); with zeta = 1 the
// damping is 2 zeta sqrt(k M_d,i) on the relative normal velocity, with the robot side's
// reflected mass only; an obstacle whose set expires mid-contact fades out C^1, the torque
// changing no faster than the fade allows; parameters read and validated by the one reader.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "collision_server/environment_query.hpp"
#include "controller/controller_core.hpp"
#include "controller/obstacle_fade.hpp"
#include "controller/parameters.hpp"
#include "controller/torque_law.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/config_error.hpp"

namespace tc = tauguard::collision;
namespace tgm = tauguard::model;
namespace ctl = tauguard::controller;

namespace {

const std::string kJustin =
    std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.collision.yaml";

/// Both arms bent in front of the body, away from limits and from each other.
tgm::VectorX armsForward(const tgm::Model& m) {
  tgm::VectorX q = tgm::VectorX::Zero(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const std::string& n = m.joints[k].name;
    if (n.find("arm") != std::string::npos) {
      if (n.back() == '2') q[k] = n.find("right") != std::string::npos ? -0.6 : 0.6;
      if (n.back() == '4') q[k] = n.find("right") != std::string::npos ? 1.2 : -1.2;
    }
    q[k] = std::clamp(q[k], m.joints[k].lower, m.joints[k].upper);
  }
  return q;
}

ctl::Config environmentOnly(double zeta) {
  ctl::Config c;
  c.cartesian.enabled = false;
  c.joint_limits.enabled = false;
  c.posture.enabled = false;
  c.environment.zeta = zeta;
  return c;
}

tc::ObstacleSet sphereSet(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double r) {
  tc::ObstacleSet set;
  std::strncpy(set.source.data(), "test", set.source.size() - 1);
  set.lifetime_s = 0.05;
  set.n = 1;
  set.obstacles[0].id = 7;
  set.obstacles[0].radius = r;
  set.obstacles[0].oMo.p = p;
  set.obstacles[0].v = v;
  return set;
}

/// The closest robot volume's point to a world point (the right hand's), at q.
Eigen::Vector3d rightHand(const tc::RobotSetup& r, const tgm::VectorX& q) {
  tgm::Data kin(r.model);
  tgm::forwardKinematics(r.model, kin, q);
  return tgm::linkPlacement(r.model, kin, r.model.linkIndex("right_hand")).p;
}

/// Environment pairs of \p world at q (self pairs left out: these tests are about obstacles).
struct Query {
  explicit Query(const tc::RobotSetup& robot)
      : r(robot), data(robot.model, robot.collision), env(robot.collision) {}
  const tc::EnvironmentReport& at(const tgm::VectorX& q, const tc::ObstacleWorld& w) {
    tc::computeDistances(r.model, r.collision, data, q);
    return tc::computeEnvironmentDistances(r.collision, data, w, env);
  }
  const tc::RobotSetup& r;
  tc::CollisionData data;
  tc::EnvironmentData env;
};

}  // namespace

TEST(EnvironmentLaw, WithoutDampingAMovingObstacleReturnsTheEnergyOfTheField) {
  // The sphere (r 0.1 m, 0.3 m/s) passes the free right hand (gravity compensated, no task):
  // the field pushes the arm and is pushed back. Power into the field is F d' = F (e^T v_b -
  // J_i q') = -dV/dt, so the work on the robot plus the work on the obstacle is
  // V(start) - V(end) = 0 once the sphere has left the field.
  const tc::RobotSetup r = tc::loadRobot(kJustin);
  const ctl::Config c = environmentOnly(0.0);
  ctl::LawData law(r.model, c);
  Query query(r);
  const tgm::VectorX q0 = armsForward(r.model);
  const Eigen::Vector3d hand = rightHand(r, q0);
  // Lateral offset for a closest approach of ~3 cm between the surfaces.
  tc::ObstacleWorld probe;
  probe.update(sphereSet(hand + Eigen::Vector3d(0, 0, 0.25), Eigen::Vector3d::Zero(), 0.1), 0);
  const double d_probe = query.at(q0, probe).pairs[0].distance;
  const double offset = 0.25 - (d_probe - 0.03);
  const double speed = 0.3, travel = 0.9, dt = 2e-4;
  const Eigen::Vector3d v(-speed, 0.0, 0.0);
  const Eigen::Vector3d start = hand + Eigen::Vector3d(0.5 * travel, 0.0, offset);
  tgm::VectorX q = q0, qd = tgm::VectorX::Zero(r.model.nv);
  tgm::Data dyn(r.model);
  double W_robot = 0.0, W_obstacle = 0.0, W_abs = 0.0, d_min = 1e9;
  const int steps = static_cast<int>(travel / speed / dt);
  for (int k = 0; k < steps; ++k) {
    tc::ObstacleWorld world;
    world.update(sphereSet(start + v * (k * dt), v, 0.1), 0);
    const tc::EnvironmentReport& rep = query.at(q, world);
    const std::span<const tauguard::ContactPair> pairs(rep.pairs.data(), rep.num_pairs);
    const Eigen::VectorXd& tau = ctl::step(r.model, c, law, q, qd, pairs, {});
    double P_obstacle = 0.0;
    for (int s = 0; s < law.n_pairs; ++s) {
      const tauguard::ContactPair& p = pairs[law.pairs[s].input_index];
      P_obstacle += law.pairs[s].field.F * p.normal.dot(p.velocity_b);
      d_min = std::min(d_min, p.distance);
    }
    const double P_robot = law.tau_coll.dot(qd);
    W_robot += P_robot * dt;
    W_obstacle += P_obstacle * dt;
    W_abs += std::abs(P_robot) * dt;
    // M qdd = tau - g - c (semi-implicit Euler).
    tgm::computeAll(r.model, dyn, q, qd);
    const Eigen::VectorXd qdd = dyn.M.ldlt().solve(tau - dyn.g - dyn.c);
    qd += dt * qdd;
    q += dt * qd;
  }
  std::printf(
      "closest approach %.4f m; work on the robot %.5f J, on the obstacle %.5f J, "
      "sum %.2e J (|work| on the robot %.5f J)\n",
      d_min, W_robot, W_obstacle, W_robot + W_obstacle, W_abs);
  EXPECT_LT(d_min, 0.1);   // it passed through the field (d0)
  EXPECT_GT(W_abs, 1e-3);  // and exchanged energy with the robot
  EXPECT_LT(std::abs(W_robot + W_obstacle), 0.02 * W_abs);
}

TEST(EnvironmentLaw, DampingUsesTheRobotSidesMassOnTheRelativeVelocity) {
  // zeta = 1: tau_coll = J_i^T (-F + 2 zeta sqrt(k M_d,i) d'), d' = e^T v_b - J_i q',
  // M_d,i = (J_i M^-1 J_i^T)^-1 from M inverted here (Eqs. (8), (18), (22), (23) as designed).
  const tc::RobotSetup r = tc::loadRobot(kJustin);
  for (const ctl::PairForm form : {ctl::PairForm::TwoRow, ctl::PairForm::Relative}) {
    ctl::Config c = environmentOnly(1.0);
    c.form = form;
    ctl::LawData law(r.model, c);
    Query query(r);
    const tgm::VectorX q = armsForward(r.model);
    tgm::VectorX qd = tgm::VectorX::Zero(r.model.nv);
    for (int k = 0; k < r.model.nv; ++k) qd[k] = 0.1 * std::sin(1.0 + k);
    const Eigen::Vector3d hand = rightHand(r, q);
    tc::ObstacleWorld probe;
    probe.update(sphereSet(hand + Eigen::Vector3d(0, 0, 0.25), Eigen::Vector3d::Zero(), 0.1), 0);
    const double d_probe = query.at(q, probe).pairs[0].distance;
    int checked = 0;
    const Eigen::Vector3d velocities[] = {Eigen::Vector3d(0.0, 0.0, -0.3),
                                          Eigen::Vector3d(0.2, -0.1, 0.0), Eigen::Vector3d::Zero()};
    for (const Eigen::Vector3d& v : velocities) {
      tc::ObstacleWorld world;
      world.update(sphereSet(hand + Eigen::Vector3d(0.0, 0.0, 0.25 - d_probe + 0.04), v, 0.1), 0);
      const tc::EnvironmentReport& rep = query.at(q, world);
      ASSERT_GT(rep.num_pairs, 0);
      const tauguard::ContactPair p = rep.pairs[0];  // one pair: its torque alone
      ASSERT_LT(p.distance, c.environment.potential.d0);
      ASSERT_GT(p.distance, 0.0);
      ctl::step(r.model, c, law, q, qd, std::span<const tauguard::ContactPair>(&p, 1), {});
      tgm::Data kin(r.model);
      tgm::computeAll(r.model, kin, q, qd);
      Eigen::Matrix3Xd Jx(3, r.model.nv);
      tgm::pointJacobianWorld(r.model, kin, p.body_a, p.point_a, Jx);
      const Eigen::RowVectorXd J_i = p.normal.transpose() * Jx;
      const double m_i = 1.0 / (J_i * kin.M.inverse() * J_i.transpose())(0, 0);
      const double F_max = c.environment.potential.F_max, d0 = c.environment.potential.d0;
      const double F = F_max / (d0 * d0) * std::pow(p.distance - d0, 2);
      const double k = 2.0 * F_max * (d0 - p.distance) / (d0 * d0);
      const double ddot = p.normal.dot(v) - J_i.dot(qd);  // relative normal velocity
      const Eigen::VectorXd expected = J_i.transpose() * (-F + 2.0 * std::sqrt(k * m_i) * ddot);
      EXPECT_LT((law.tau_coll - expected).norm(), 1e-9 * std::max(1.0, expected.norm()))
          << "form " << static_cast<int>(form) << " v " << v.transpose();
      ++checked;
    }
    EXPECT_EQ(checked, 3);
  }
}

TEST(EnvironmentLaw, CriticalDampingStopsTheApproachWithoutRebound) {
  // A sphere moving at 0.3 m/s hits the free right hand (gravity compensated, no task). In
  // the obstacle's frame the hand arrives at the impact speed and meets the field's spring.
  // With zeta = 0 the field returns the energy: the hand leaves the obstacle at about the
  // impact speed (an elastic bounce, relative normal speed reversed). With zeta = 1 the
  // approach is damped as designed: the relative normal speed decays to rest without
  // reversing (only what the field's residual push gives, far below the impact speed).
  const tc::RobotSetup r = tc::loadRobot(kJustin);
  const tgm::VectorX q0 = armsForward(r.model);
  const Eigen::Vector3d hand = rightHand(r, q0);
  double rebound[2] = {0.0, 0.0};
  for (int z = 0; z < 2; ++z) {
    const ctl::Config c = environmentOnly(z == 0 ? 0.0 : 1.0);
    ctl::LawData law(r.model, c);
    Query query(r);
    tc::ObstacleWorld probe;
    probe.update(sphereSet(hand + Eigen::Vector3d(0, 0, 0.25), Eigen::Vector3d::Zero(), 0.1), 0);
    const double d_probe = query.at(q0, probe).pairs[0].distance;
    const Eigen::Vector3d centre0 = hand + Eigen::Vector3d(0, 0, 0.25 - d_probe + 0.12);
    const Eigen::Vector3d v(0, 0, -0.3);
    const double dt = 2e-4;
    tgm::VectorX q = q0, qd = tgm::VectorX::Zero(r.model.nv);
    tgm::Data dyn(r.model);
    double ddot_min = 0.0, ddot_max_after = -1e9;
    for (int k = 0; k < 5000; ++k) {
      tc::ObstacleWorld world;
      world.update(sphereSet(centre0 + v * (k * dt), v, 0.1), 0);
      const tc::EnvironmentReport& rep = query.at(q, world);
      const std::span<const tauguard::ContactPair> pairs(rep.pairs.data(), rep.num_pairs);
      const Eigen::VectorXd& tau = ctl::step(r.model, c, law, q, qd, pairs, {});
      if (rep.num_pairs > 0) {  // the closest pair's relative normal speed
        const tauguard::ContactPair& p = rep.pairs[0];
        Eigen::Matrix3Xd Jx(3, r.model.nv);
        tgm::forwardKinematics(r.model, dyn, q);
        tgm::pointJacobianWorld(r.model, dyn, p.body_a, p.point_a, Jx);
        const double ddot = p.normal.dot(p.velocity_b) - p.normal.dot(Jx * qd);
        if (ddot < ddot_min) {
          ddot_min = ddot;
          ddot_max_after = ddot;
        }
        ddot_max_after = std::max(ddot_max_after, ddot);
      }
      tgm::computeAll(r.model, dyn, q, qd);
      qd += dt * dyn.M.ldlt().solve(tau - dyn.g - dyn.c);
      q += dt * qd;
    }
    rebound[z] = ddot_max_after / -ddot_min;
    std::printf(
        "zeta %.0f: impact d' %.3f m/s, largest separation speed after it %.3f m/s "
        "(%.0f %%)\n",
        z == 0 ? 0.0 : 1.0, ddot_min, ddot_max_after, 100.0 * rebound[z]);
    EXPECT_LT(ddot_min, -0.2);  // it was an impact
  }
  EXPECT_GT(rebound[0], 0.6);  // undamped: the field throws the hand back
  EXPECT_LT(rebound[1], 0.3);  // critically damped
}

TEST(EnvironmentLaw, AnExpiredSetFadesOutNoFasterThanTheFadeAllows) {
  // The right hand held by the impedance, a static sphere 2 cm from it: force and activation.
  // Its set expires (no newer set within its lifetime): the world drops and reports it, the
  // fade keeps its pairs with a weight going 1 -> 0 over fade_time, C^1.
  const tc::RobotSetup r = tc::loadRobot(kJustin);
  ctl::Config c = environmentOnly(0.7);
  c.cartesian.enabled = true;
  c.cartesian.link = "right_tcp";
  c.environment.fade_time = 0.2;
  ctl::LawData law(r.model, c);
  Query query(r);
  const tgm::VectorX q = armsForward(r.model);
  const tgm::VectorX qd = tgm::VectorX::Zero(r.model.nv);
  const Eigen::Vector3d hand = rightHand(r, q);
  tc::ObstacleWorld probe;
  probe.update(sphereSet(hand + Eigen::Vector3d(0, 0, 0.25), Eigen::Vector3d::Zero(), 0.1), 0);
  const double d_probe = query.at(q, probe).pairs[0].distance;
  const tc::ObstacleSet set =
      sphereSet(hand + Eigen::Vector3d(0, 0, 0.25 - d_probe + 0.02), Eigen::Vector3d::Zero(), 0.1);
  // The impedance target displaced towards the sphere, so level b pushes into the field.
  ctl::Targets targets;
  tgm::Data kin(r.model);
  tgm::forwardKinematics(r.model, kin, q);
  const tgm::SE3 X = tgm::linkPlacement(r.model, kin, r.model.linkIndex("right_tcp"));
  targets.cartesian.p = X.p + Eigen::Vector3d(0, 0, 0.05);
  targets.cartesian.R = X.R;
  ctl::ObstacleFade fade(r.collision, c.environment.fade_time);
  std::vector<tauguard::ContactPair> used;
  used.reserve(64);
  std::vector<tc::Obstacle> obstacles(16);
  tc::ObstacleWorld world;
  world.update(set, 0);
  const double dt = 1e-3;
  std::vector<Eigen::VectorXd> tau;
  for (int k = 0; k < 400; ++k) {
    const std::int64_t now = static_cast<std::int64_t>(k * dt * 1e9);
    world.expire(now);  // lifetime 0.05 s: expires at k = 51
    const tc::EnvironmentReport& rep = query.at(q, world);
    for (int i = 0; i < rep.num_pairs; ++i) obstacles[i] = world.placed(rep.obstacle[i]).obstacle;
    fade.update(k * dt, std::span<const tauguard::ContactPair>(rep.pairs.data(), rep.num_pairs),
                std::span<const tc::Obstacle>(obstacles.data(), rep.num_pairs), query.data.kin,
                used);
    tau.push_back(ctl::step(r.model, c, law, q, qd, used, targets));
  }
  EXPECT_EQ(world.expired(), 1u);
  EXPECT_STREQ(world.lastExpired(), "test");
  const int k_exp = 51;
  const double jump = (tau[k_exp - 1] - tau.back()).norm();  // what dropping it would do at once
  double max_step = 0.0, first_step = (tau[k_exp] - tau[k_exp - 1]).norm();
  for (std::size_t k = k_exp; k < tau.size(); ++k)
    max_step = std::max(max_step, (tau[k] - tau[k - 1]).norm());
  const double allowed = 1.5 * dt / c.environment.fade_time;  // max |dw/dt| dt
  std::printf(
      "expired at %d ms: step without fade %.3f Nm; with it: first %.2e Nm, largest "
      "%.4f Nm per ms (fade bound x jump: %.4f Nm)\n",
      k_exp, jump, first_step, max_step, allowed * jump);
  EXPECT_GT(jump, 1.0);
  // The torque before expiry is steady (static scene) and the fade starts with zero slope.
  EXPECT_LT((tau[k_exp - 1] - tau[k_exp - 2]).norm(), 1e-9);
  // C^1: the first cycle's weight change is 3 (dt/T)^2, not dt/T (a linear fade's).
  const double phi1 = dt / c.environment.fade_time;
  EXPECT_LT(first_step, 2.0 * 3.0 * phi1 * phi1 * jump);
  // tau is a polynomial in w of degree <= 2 (force linear, projector linear per pair): its
  // rate is at most 2 |tau(1) - tau(0)| |dw/dt|.
  EXPECT_LE(max_step, 2.0 * allowed * jump);
  EXPECT_LT((tau[k_exp + 200] - tau.back()).norm(), 1e-9);  // gone after fade_time
  EXPECT_EQ(fade.tracked(), 0);
}

TEST(EnvironmentLaw, ParametersOfTheirOwnAreReadAndValidated) {
  const ctl::Config c =
      ctl::loadConfigFile(std::string(TAUGUARD_SOURCE_DIR) + "/config/controller.yaml");
  EXPECT_EQ(c.environment.zeta, 0.7);
  EXPECT_EQ(c.environment.fade_time, 0.2);
  EXPECT_EQ(ctl::reachDistance(c, tauguard::PairClass::Environment), 0.13);
  const std::string base =
      "collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 8}\n"
      "transition: {z1: 0.05, z2: 0.13}\ncartesian: {enabled: false}\n";
  const ctl::Config own = ctl::loadConfigString(
      base + "environment: {F_max: 50, d0: 0.2, zeta: 1.0, z1: 0.1, z2: 0.25, fade_time: 0.5}\n",
      "own.yaml");
  EXPECT_EQ(own.environment.potential.F_max, 50.0);
  EXPECT_EQ(own.environment.shaping.z2, 0.25);
  EXPECT_EQ(ctl::reachDistance(own, tauguard::PairClass::Environment), 0.25);
  EXPECT_EQ(ctl::reachDistance(own), 0.13);
  const ctl::Config absent = ctl::loadConfigString(base, "absent.yaml");
  EXPECT_EQ(absent.environment.zeta, 0.5);  // the collision section's
  EXPECT_EQ(absent.environment.shaping.z1, 0.05);
  auto fails = [&](const std::string& env, const std::string& field) {
    try {
      ctl::loadConfigString(base + env, "bad.yaml");
      ADD_FAILURE() << "accepted: " << env;
    } catch (const tauguard::ConfigError& e) {
      EXPECT_EQ(e.file(), "bad.yaml");
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_GT(e.line(), 0);
    }
  };
  fails("environment: {F_max: 30, d0: 0.1, zeta: 0.5, z1: 0.1, z2: 0.05}\n", "environment.z2");
  fails("environment: {F_max: -1, d0: 0.1, zeta: 0.5, z1: 0.05, z2: 0.13}\n", "environment.F_max");
  fails("environment: {F_max: 30, d0: 0.1, zeta: 0.5, z1: 0.05, z2: 0.13, fade_time: 0}\n",
        "environment.fade_time");
  fails("environment: {F_max: 30, d0: 0.1, zeta: 0.5, z1: 0.05, z2: 0.13, fade: 1}\n",
        "environment.fade");
  fails("environment: {F_max: 30, zeta: 0.5, z1: 0.05, z2: 0.13}\n", "environment.d0");
}

TEST(EnvironmentLaw, TheControllerCoreReevaluatesObstaclePairsAndFadesARemovedObstacle) {
  // Through the controller's core and its intake, as the process runs them: each state's
  // report (self and environment pairs, lockstep, age 0) is re-evaluated at q_k; the
  // environment pairs equal the query's at the same state; the source removes the obstacle
  // mid-contact at 50 ms and the torque fades out no faster than the fade allows.
  const tc::RobotSetup r = tc::loadRobot(kJustin);
  ctl::Config c = environmentOnly(0.7);
  c.cartesian.enabled = true;
  c.cartesian.link = "right_tcp";
  ctl::ControllerCore core(r.model, c, nullptr, 1e-3, 2.0, &r.collision);
  ctl::ContactIntake intake(r.model, 2, ctl::ContactIntake::kLockstepBudgetNs);
  Query query(r);
  const tgm::VectorX q = armsForward(r.model);
  const tgm::VectorX qd = tgm::VectorX::Zero(r.model.nv);
  const Eigen::Vector3d hand = rightHand(r, q);
  tc::ObstacleWorld probe;
  probe.update(sphereSet(hand + Eigen::Vector3d(0, 0, 0.25), Eigen::Vector3d::Zero(), 0.1), 0);
  const double d_probe = query.at(q, probe).pairs[0].distance;
  tc::ObstacleWorld world;
  tc::ObstacleSet set =
      sphereSet(hand + Eigen::Vector3d(0, 0, 0.25 - d_probe + 0.02), Eigen::Vector3d::Zero(), 0.1);
  set.lifetime_s = 10.0;
  world.update(set, 0);
  std::vector<tc::Obstacle> obstacles(16);
  std::vector<Eigen::VectorXd> tau;
  for (std::uint64_t k = 0; k < 400; ++k) {
    if (k == 50) {
      ASSERT_TRUE(world.remove(tc::sourceId("test")));
    }
    const tc::DistanceReport self = tc::computeDistances(r.model, r.collision, query.data, q);
    const tc::EnvironmentReport& env =
        tc::computeEnvironmentDistances(r.collision, query.data, world, query.env);
    for (int i = 0; i < env.num_pairs; ++i) obstacles[i] = world.placed(env.obstacle[i]).obstacle;
    intake.beginState({1, k});
    ASSERT_EQ(intake.offer({1, k}, self.num_pairs, self.pairs, self.reporting_distance,
                           self.cutoff_distance, self.overflow),
              ctl::PairsOffer::Taken);
    ASSERT_TRUE(intake.offerEnvironment(
        std::span<const tauguard::ContactPair>(env.pairs.data(), env.num_pairs),
        std::span<const tc::Obstacle>(obstacles.data(), env.num_pairs), env.cutoff_distance,
        env.overflow));
    ctl::ContactReport report;
    ASSERT_EQ(intake.select(report), ctl::Contacts::Fresh);
    // The core's cycle allocates nothing (sphere obstacles), also while one fades (k >= 50).
    if (k >= 2) tauguard::test::AllocationCounter::start();
    const Eigen::VectorXd& t = core.compute(k, q, qd, ctl::Contacts::Fresh, report);
    if (k >= 2) {
      EXPECT_EQ(tauguard::test::AllocationCounter::stop(), 0) << "state " << k;
    }
    tau.push_back(t);
    if (k < 50) {
      ASSERT_EQ(core.environmentPairs().size(), static_cast<std::size_t>(env.num_pairs));
      for (int i = 0; i < env.num_pairs; ++i) {
        EXPECT_EQ(core.environmentPairs()[i].distance, env.pairs[i].distance);
        EXPECT_EQ(core.environmentPairs()[i].weight, 1.0);
      }
      EXPECT_EQ(core.minObstacleDistance(), env.pairs[0].distance);
    }
  }
  const double jump = (tau[49] - tau.back()).norm();
  double max_step = 0.0;
  for (std::size_t k = 50; k < tau.size(); ++k)
    max_step = std::max(max_step, (tau[k] - tau[k - 1]).norm());
  const double allowed = 1.5 * 1e-3 / c.environment.fade_time;
  std::printf("removed at 50 ms: step without fade %.3f Nm, largest with it %.4f Nm per ms\n", jump,
              max_step);
  EXPECT_GT(jump, 1.0);
  EXPECT_LE(max_step, 2.0 * allowed * jump);
  EXPECT_TRUE(core.environmentPairs().empty());
}

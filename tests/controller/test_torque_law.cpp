// Law (45) assembled: continuity along smooth trajectories crossing activation boundaries
// (shaped) vs the jumps of the classical hard switch (the paper's Fig. 12); full activation
// blocks the lower level along the constraint; explicit priority order; overflow; relative
// form; joint-limit level.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "controller/torque_law.hpp"
#include "law_fixture.hpp"
#include "services/model/dynamics.hpp"

using namespace tauguard;
using namespace tauguard::controller;

namespace {

struct Trajectory {
  Eigen::VectorXd q0, A[3], w[3], phi[3];
  Eigen::VectorXd q(double t) const {
    Eigen::VectorXd r = q0;
    for (int m = 0; m < 3; ++m)
      r += (A[m].array() * (w[m].array() * t + phi[m].array()).sin()).matrix();
    return r;
  }
  Eigen::VectorXd qd(double t) const {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(q0.size());
    for (int m = 0; m < 3; ++m)
      r += (A[m].array() * w[m].array() * (w[m].array() * t + phi[m].array()).cos()).matrix();
    return r;
  }
};

Trajectory randomTrajectory(const model::Model& m, unsigned seed, double amplitude) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Trajectory T;
  T.q0.resize(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const auto& j = m.joints[static_cast<std::size_t>(k)];
    T.q0[k] =
        j.continuous ? 0.0 : 0.5 * (j.lower + j.upper) + 0.2 * (u(rng) - 0.5) * (j.upper - j.lower);
  }
  for (int h = 0; h < 3; ++h) {
    T.A[h].resize(m.nv);
    T.w[h].resize(m.nv);
    T.phi[h].resize(m.nv);
    for (int k = 0; k < m.nv; ++k) {
      T.A[h][k] = amplitude * (0.5 + u(rng)) / (h + 1);
      T.w[h][k] = 0.8 + 2.5 * u(rng);
      T.phi[h][k] = 6.28 * u(rng);
    }
  }
  return T;
}

struct Scenario {
  test::TestRobot robot;
  std::vector<test::SpherePair> spheres;
  Trajectory traj;
  CartesianTarget target;
  double T_end = 4.0;
};

/// Spheres on the robot's candidate link pairs, radii chosen so each pair's distance sweeps
/// through the transition interval [z1, z2] and the field d0 along the trajectory.
Scenario makeScenario(unsigned seed) {
  Scenario s;
  s.robot = test::loadTwoArmRobot();
  const auto& m = s.robot.model;
  s.traj = randomTrajectory(m, seed, 0.25);
  model::Data d(m);
  for (const auto& [a, b] : s.robot.link_pairs) {
    test::SpherePair sp{m.linkIndex(a), m.linkIndex(b), Eigen::Vector3d::Zero(),
                        Eigen::Vector3d::Zero(), 0.0};
    double lo = 1e9, hi = -1e9;
    for (double t = 0; t <= s.T_end; t += 0.01) {
      model::forwardKinematics(m, d, s.traj.q(t));
      const double dist = test::makeContact(m, d, sp).distance;
      lo = std::min(lo, dist);
      hi = std::max(hi, dist);
    }
    // map [lo, hi] so that the middle is at 0.09 m (between z1 = 0.05 and z2 = 0.13)
    sp.radius = 0.5 * (lo + hi) - 0.09;
    s.spheres.push_back(sp);
  }
  model::forwardKinematics(m, d, s.traj.q(0.0));
  const model::SE3 X = model::linkPlacement(m, d, m.linkIndex(s.robot.tcp));
  s.target.p = X.p + Eigen::Vector3d(0.15, -0.1, 0.1);
  s.target.R = X.R * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return s;
}

Config baseConfig(const Scenario& s) {
  Config c;  // Table III #2 defaults
  c.cartesian.link = s.robot.tcp;
  c.joint_limits.enabled = false;
  return c;
}

struct RunStats {
  double max_step = 0.0;  ///< max ||delta tau_cmd|| per step
  double max_tau_b = 0.0;
  double max_bound_excess = -1e9;  ///< max of ||dtau|| - bound (shaped check)
  int transition_samples = 0;      ///< samples with some 0 < a < 1
  int activation_rate_violations = 0;
  double max_rate_ratio = 0.0;  ///< max |da| / (N'max |dd|)
};

/// Runs the law along the trajectory with step dt; in shaped mode checks per step
///   |da_i| <= N'max |dd_i|
/// and records ||dtau_cmd|| - (N'max sum_i |dd_i| ||tau_b|| + ||dtau_free||), where
/// tau_free is the same law with every activation forced to 0 (no transition at all).
/// \p server_order: pass the pairs sorted by distance, most critical first, as the collision
/// server reports them (then only for check_bound = false: the input indices move).
RunStats run(const Scenario& s, const Config& c, double dt, bool check_bound,
             bool server_order = false) {
  const auto& m = s.robot.model;
  LawData data(m, c), data_free(m, c);
  Config c_free = c;
  c_free.mode = ProjectionMode::Shaped;
  c_free.shaping = {TransitionShape::Cubic, -2.0,
                    -1.0};  // a = 0 for every d >= -1: nothing projected
  model::Data md(m);
  std::vector<ContactPair> pairs(s.spheres.size());
  Targets targets;
  targets.cartesian = s.target;
  RunStats st;
  Eigen::VectorXd prev, prev_free;
  std::vector<double> prev_a(pairs.size(), 0.0), prev_d(pairs.size(), 0.0);
  const double Np = maxSlope(c.shaping);
  for (int k = 0; k * dt <= s.T_end; ++k) {
    const double t = k * dt;
    const Eigen::VectorXd q = s.traj.q(t), qd = s.traj.qd(t);
    model::forwardKinematics(m, md, q);
    for (std::size_t i = 0; i < pairs.size(); ++i)
      pairs[i] = test::makeContact(m, md, s.spheres[i]);
    if (server_order)
      std::stable_sort(pairs.begin(), pairs.end(), [](const ContactPair& x, const ContactPair& y) {
        return x.distance < y.distance;
      });
    const Eigen::VectorXd tau = step(m, c, data, q, qd, pairs, targets);
    const Eigen::VectorXd tau_free = step(m, c_free, data_free, q, qd, pairs, targets);
    std::vector<double> a(pairs.size(), 0.0);
    for (int p = 0; p < data.n_pairs; ++p) {
      const auto& ps = data.pairs[static_cast<std::size_t>(p)];
      a[static_cast<std::size_t>(ps.input_index)] = ps.a_des;
      if (ps.a_des > 0.0 && ps.a_des < 1.0) ++st.transition_samples;
    }
    st.max_tau_b = std::max(st.max_tau_b, data.tau_b.norm());
    if (k > 0) {
      const double dtau = (tau - prev).norm();
      st.max_step = std::max(st.max_step, dtau);
      if (check_bound) {
        double sum_dd = 0.0;
        for (std::size_t i = 0; i < pairs.size(); ++i) {
          const double dd = std::abs(pairs[i].distance - prev_d[i]);
          const double da = std::abs(a[i] - prev_a[i]);
          sum_dd += dd;
          if (da > Np * dd * (1 + 1e-9) + 1e-12) ++st.activation_rate_violations;
          if (dd > 0) st.max_rate_ratio = std::max(st.max_rate_ratio, da / (Np * dd));
        }
        const double bound = Np * sum_dd * data.tau_b.norm() + (tau_free - prev_free).norm();
        st.max_bound_excess = std::max(st.max_bound_excess, dtau - bound);
      }
    }
    prev = tau;
    prev_free = tau_free;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      prev_a[i] = a[i];
      prev_d[i] = pairs[i].distance;
    }
  }
  return st;
}

}  // namespace

TEST(TorqueLaw, ShapedLawIsContinuousAndClassicalJumps) {
  const Scenario s = makeScenario(42);
  Config shaped = baseConfig(s);
  Config classical = shaped;
  classical.mode = ProjectionMode::Classical;
  const double dt = 1e-3;
  const RunStats a1 = run(s, shaped, dt, true), a4 = run(s, shaped, dt / 4, true);
  const RunStats c1 = run(s, classical, dt, false), c4 = run(s, classical, dt / 4, false);
  ASSERT_GT(a1.transition_samples, 50) << "trajectory does not cross the transition interval";
  EXPECT_EQ(a1.activation_rate_violations, 0);
  EXPECT_EQ(a4.activation_rate_violations, 0);
  EXPECT_GT(a1.max_rate_ratio, 0.8);  // the slope N'max is actually reached
  // Per-step change within the bound N'max implies (plus the transition-free law's change);
  // slack for the second-order terms (rotation of the directions): 2 % of the max step.
  EXPECT_LE(a1.max_bound_excess, 0.02 * a1.max_step) << "max step " << a1.max_step;
  EXPECT_LE(a4.max_bound_excess, 0.02 * a4.max_step);
  // Continuity: the per-step change shrinks with the step. Not by 4x for dt/4: the damping
  // (22) scales with sqrt(k), k ~ (d0 - d), so it is only Hoelder-1/2 in d at d0 (the paper's
  // "continuous but not continuously differentiable" damping forces): expect >= sqrt(4) - 10 %.
  EXPECT_GT(a1.max_step / a4.max_step, 1.8) << a1.max_step << " " << a4.max_step;
  // Classical: jumps (Fig. 12) that do not shrink with the step and are a sizeable part of tau_b.
  EXPECT_LT(c1.max_step / c4.max_step, 1.5) << c1.max_step << " " << c4.max_step;
  EXPECT_GT(c4.max_step, 0.05 * c4.max_tau_b);
  EXPECT_GT(c4.max_step, 10.0 * a4.max_step);
  // Re-sorting by distance each cycle swaps non-commuting projectors: that jumps too.
  Config by_distance = shaped;
  by_distance.priority = PriorityOrder::Distance;
  const RunStats s1 = run(s, by_distance, dt, false), s4 = run(s, by_distance, dt / 4, false);
  EXPECT_GT(s4.max_step, 10.0 * a4.max_step);
  EXPECT_LT(s1.max_step / s4.max_step, 1.5);
  std::printf("distance-sorted: max step %.4g (dt) %.4g (dt/4)\n", s1.max_step, s4.max_step);
  std::printf("shaped: max step %.4g (dt) %.4g (dt/4); classical: %.4g %.4g; max ||tau_b|| %.4g\n",
              a1.max_step, a4.max_step, c1.max_step, c4.max_step, a1.max_tau_b);
}

// `priority: input` keeps the caller's order. The collision server reports its pairs sorted by
// distance (most critical first), so in the process system input order is distance order and
// the law jumps exactly as with `priority: distance` when two partially active pairs cross;
// identity order does not care how the pairs arrive.
TEST(TorqueLaw, InputPriorityIsDistanceOrderWhenTheServerSorts) {
  const Scenario s = makeScenario(42);
  Config by_input = baseConfig(s);
  by_input.priority = PriorityOrder::Input;
  Config by_distance = by_input;
  by_distance.priority = PriorityOrder::Distance;
  Config by_identity = by_input;
  by_identity.priority = PriorityOrder::Identity;
  const double dt = 1e-3;
  const RunStats in1 = run(s, by_input, dt, false, true),
                 in4 = run(s, by_input, dt / 4, false, true);
  const RunStats ds4 = run(s, by_distance, dt / 4, false, true);
  const RunStats id1 = run(s, by_identity, dt, false, true),
                 id4 = run(s, by_identity, dt / 4, false, true);
  const RunStats id4_fixed = run(s, by_identity, dt / 4, false, false);
  // Input on server-sorted pairs = distance order: the same jump, not shrinking with the step.
  EXPECT_NEAR(in4.max_step, ds4.max_step, 1e-9 * ds4.max_step);
  EXPECT_LT(in1.max_step / in4.max_step, 1.5) << in1.max_step << " " << in4.max_step;
  EXPECT_GT(in4.max_step, 10.0 * id4.max_step);
  // Identity: continuous whatever order the pairs come in.
  EXPECT_GT(id1.max_step / id4.max_step, 1.8);
  EXPECT_NEAR(id4.max_step, id4_fixed.max_step, 1e-9 * id4_fixed.max_step);
  // Input with a fixed caller order (the pairs in the same order every cycle) is continuous.
  const RunStats in4_fixed = run(s, by_input, dt / 4, false, false),
                 in1_fixed = run(s, by_input, dt, false, false);
  EXPECT_GT(in1_fixed.max_step / in4_fixed.max_step, 1.8);
  std::printf("input on server order: max step %.4g (dt) %.4g (dt/4); identity %.4g (dt/4)\n",
              in1.max_step, in4.max_step, id4.max_step);
}

TEST(TorqueLaw, MaxPairsBelowOneIsRejected) {
  const test::TestRobot robot = test::loadTwoArmRobot();
  for (const int bad : {0, -1}) {
    Config c;
    c.cartesian.link = robot.tcp;
    c.max_pairs = bad;
    try {
      LawData d(robot.model, c);
      ADD_FAILURE() << "max_pairs " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(
          std::string(e.what()).find("max_pairs must be >= 1 (got " + std::to_string(bad) + ")"),
          std::string::npos)
          << e.what();
    }
  }
  Config c;
  c.cartesian.link = robot.tcp;
  c.max_pairs = 1;  // the smallest workspace works: the closest pair in range is kept
  LawData d(robot.model, c);
  model::Data md(robot.model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.model.nv),
                  qd = Eigen::VectorXd::Zero(robot.model.nv);
  model::forwardKinematics(robot.model, md, q);
  const auto& [a, b] = robot.link_pairs[0];
  test::SpherePair sp{robot.model.linkIndex(a), robot.model.linkIndex(b), Eigen::Vector3d::Zero(),
                      Eigen::Vector3d::Zero(), 0.0};
  std::vector<ContactPair> pairs{test::makeContact(robot.model, md, sp),
                                 test::makeContact(robot.model, md, sp)};
  pairs[0].distance = 0.08;
  pairs[1].distance = 0.06;
  Targets targets;
  targets.cartesian.p = model::linkPlacement(robot.model, md, robot.model.linkIndex(robot.tcp)).p;
  step(robot.model, c, d, q, qd, pairs, targets);
  ASSERT_EQ(d.n_pairs, 1);
  EXPECT_EQ(d.pairs[0].input_index, 1);
  EXPECT_EQ(d.pairs_dropped, 1);
  EXPECT_TRUE(d.tau_cmd.allFinite());
}

namespace {
struct Static {
  test::TestRobot robot;
  Eigen::VectorXd q, qd;
  model::Data md;
  Targets targets;
  explicit Static(unsigned seed) : robot(test::loadTwoArmRobot()), md(robot.model) {
    const Trajectory T = randomTrajectory(robot.model, seed, 0.2);
    q = T.q(0.3);
    qd = T.qd(0.3);
    model::forwardKinematics(robot.model, md, q);
    const model::SE3 X = model::linkPlacement(robot.model, md, robot.model.linkIndex(robot.tcp));
    targets.cartesian.p = X.p + Eigen::Vector3d(0.1, 0.1, -0.1);
    targets.cartesian.R = X.R;
  }
  ContactPair pair(int idx, double distance) {
    const auto& m = robot.model;
    const auto& [a, b] = robot.link_pairs[static_cast<std::size_t>(idx)];
    test::SpherePair sp{m.linkIndex(a), m.linkIndex(b), Eigen::Vector3d::Zero(),
                        Eigen::Vector3d::Zero(), 0.0};
    ContactPair p = test::makeContact(m, md, sp);
    p.distance = distance;
    return p;
  }
};

Eigen::MatrixXd pairRows(const LawData& d, int s) {
  return d.J_rows.middleRows(2 * s, 2);
}
}  // namespace

TEST(TorqueLaw, FullActivationBlocksLowerLevelAlongConstraint) {
  Static S(3);
  Config c;
  c.cartesian.link = S.robot.tcp;
  c.joint_limits.enabled = false;
  LawData d(S.robot.model, c);
  std::vector<ContactPair> pairs{S.pair(0, 0.03)};  // d < z1: a = 1
  step(S.robot.model, c, d, S.q, S.qd, pairs, S.targets);
  ASSERT_EQ(d.n_pairs, 1);
  EXPECT_EQ(d.pairs[0].a_des, 1.0);
  ASSERT_EQ(d.pairs[0].dirs.count, 2);
  ASSERT_GT(d.pairs[0].dirs.sigma[1], c.rank.sigma_hi);
  const Eigen::MatrixXd J = pairRows(d, 0);
  EXPECT_GT((J * d.tau_b).norm(), 1e-3);        // the impedance does push along the pair
  EXPECT_LT((J * d.tau_b_proj).norm(), 1e-10);  // ... and none of it passes
  // At a = 0 (d > z2) everything passes.
  pairs[0].distance = 0.2;
  step(S.robot.model, c, d, S.q, S.qd, pairs, S.targets);
  EXPECT_TRUE(d.tau_b_proj.isApprox(d.tau_b));
  EXPECT_TRUE(d.tau_coll.isZero(0));
  // Law (45) sums up: tau_cmd = g + tau_coll + prod N tau_b (no level a here).
  pairs[0].distance = 0.07;
  step(S.robot.model, c, d, S.q, S.qd, pairs, S.targets);
  EXPECT_TRUE(d.tau_cmd.isApprox(d.model_data.g + d.tau_coll + d.tau_b_proj, 1e-12));
  EXPECT_GT(d.tau_coll.norm(), 0.0);
  EXPECT_GT(d.r_sec, 0.0);
  EXPECT_LT(d.r_sec, 1.0);
}

TEST(TorqueLaw, PriorityOrderIsExplicit) {
  Static S(4);
  Config c;
  c.cartesian.link = S.robot.tcp;
  c.joint_limits.enabled = false;
  c.rank = {0.0, 1e-9};
  c.priority = PriorityOrder::Distance;
  LawData d(S.robot.model, c);
  const auto& m = S.robot.model;
  // Two fully active pairs whose constraint rows overlap: successive projection blocks the
  // priority-1 pair exactly, the other only approximately.
  std::vector<ContactPair> pairs{S.pair(0, 0.02), S.pair(3, 0.04)};
  auto blocked = [&](int input_index) {
    for (int s = 0; s < d.n_pairs; ++s)
      if (d.pairs[static_cast<std::size_t>(s)].input_index == input_index)
        return (pairRows(d, s) * d.tau_b_proj).norm();
    return -1.0;
  };
  step(m, c, d, S.q, S.qd, pairs, S.targets);
  EXPECT_EQ(d.pairs[0].input_index, 0);  // most critical first
  EXPECT_LT(blocked(0), 1e-10);
  pairs[0].distance = 0.045;  // now pair 1 is the most critical
  step(m, c, d, S.q, S.qd, pairs, S.targets);
  EXPECT_EQ(d.pairs[0].input_index, 1);
  EXPECT_LT(blocked(1), 1e-10);
  c.priority = PriorityOrder::Input;  // as given by the caller, whatever the distances
  step(m, c, d, S.q, S.qd, pairs, S.targets);
  EXPECT_EQ(d.pairs[0].input_index, 0);
  EXPECT_LT(blocked(0), 1e-10);
  c.priority =
      PriorityOrder::Identity;  // fixed by (link_a, link_b): input order reversed -> same order
  std::swap(pairs[0], pairs[1]);
  step(m, c, d, S.q, S.qd, pairs, S.targets);
  const int first = pairs[0].link_a < pairs[1].link_a || (pairs[0].link_a == pairs[1].link_a &&
                                                          pairs[0].link_b < pairs[1].link_b)
                        ? 0
                        : 1;
  EXPECT_EQ(d.pairs[0].input_index, first);
  EXPECT_LT(blocked(first), 1e-10);
}

TEST(TorqueLaw, OverflowKeepsMostCriticalAndReportsIt) {
  Static S(5);
  Config c;
  c.cartesian.link = S.robot.tcp;
  c.max_pairs = 3;
  c.priority = PriorityOrder::Distance;
  LawData d(S.robot.model, c);
  std::vector<ContactPair> pairs;
  const double dist[] = {0.09, 0.02, 0.5, 0.07, 0.01, 0.08, std::nan("")};
  for (int i = 0; i < 7; ++i) pairs.push_back(S.pair(i % 4, dist[i]));
  step(S.robot.model, c, d, S.q, S.qd, pairs, S.targets);
  EXPECT_TRUE(d.overflow);
  EXPECT_EQ(d.pairs_dropped, 2);  // 5 in range (0.5 and NaN are not), capacity 3
  ASSERT_EQ(d.n_pairs, 3);
  EXPECT_EQ(d.pairs[0].input_index, 4);
  EXPECT_EQ(d.pairs[1].input_index, 1);
  EXPECT_EQ(d.pairs[2].input_index, 3);
  EXPECT_TRUE(d.tau_cmd.allFinite());
  pairs.resize(2);
  step(S.robot.model, c, d, S.q, S.qd, pairs, S.targets);
  EXPECT_FALSE(d.overflow);
}

TEST(TorqueLaw, RelativeFormHasTheSameRepulsionAndBlocksTheDistanceDirection) {
  Static S(6);
  Config c;
  c.cartesian.link = S.robot.tcp;
  c.joint_limits.enabled = false;
  Config cr = c;
  cr.form = PairForm::Relative;
  LawData d(S.robot.model, c), dr(S.robot.model, cr);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(S.robot.model.nv);
  std::vector<ContactPair> pairs{S.pair(0, 0.03)};
  step(S.robot.model, c, d, S.q, zero, pairs, S.targets);
  step(S.robot.model, cr, dr, S.q, zero, pairs, S.targets);
  EXPECT_TRUE(d.tau_coll.isApprox(dr.tau_coll, 1e-12));  // F (J_j - J_i)^T at rest
  const Eigen::RowVectorXd Jrel = dr.J_rows.row(0);
  EXPECT_LT(std::abs(Jrel.dot(dr.tau_b_proj)), 1e-10);
  // with velocity both damp: the relative form damps d' with the relative mass
  step(S.robot.model, cr, dr, S.q, S.qd, pairs, S.targets);
  EXPECT_GT(dr.pairs[0].D(0, 0), 0.0);
}

TEST(TorqueLaw, JointLimitLevelLocksTheJointForLowerLevels) {
  Static S(7);
  const auto& m = S.robot.model;
  Config c;
  c.cartesian.link = S.robot.tcp;
  LawData d(m, c);
  int k = -1;
  for (int j = 0; j < m.nv && k < 0; ++j)
    if (!m.joints[static_cast<std::size_t>(j)].continuous) k = j;
  ASSERT_GE(k, 0);
  Eigen::VectorXd q = S.q;
  q[k] = m.joints[static_cast<std::size_t>(k)].lower + 0.02;  // inside z1 = 0.05 rad
  std::vector<ContactPair> pairs{S.pair(0, 0.06)};
  step(m, c, d, q, S.qd, pairs, S.targets);
  EXPECT_EQ(d.a_joint[k], 1.0);
  EXPECT_GT(d.tau_a[k] + 0.0, -1e9);
  EXPECT_NEAR(d.tau_cmd[k], d.model_data.g[k] + d.tau_a[k],
              1e-12);  // N_a removes lower levels on joint k
  EXPECT_GT(repulsiveForce(c.joint_limits.field, 0.02), 0.0);
  // the repulsion pushes away from the lower limit (at rest)
  step(m, c, d, q, Eigen::VectorXd::Zero(m.nv), pairs, S.targets);
  EXPECT_NEAR(d.tau_a[k], repulsiveForce(c.joint_limits.field, 0.02), 1e-12);
}

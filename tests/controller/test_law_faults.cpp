// Failures of the law act and are reported (controller/torque_law.hpp, "Failures act"):
//  - M(q) not positive definite or not finite: the law answers with its safe torque
//    g - D_safe q', no M^-1 of an earlier cycle is reused, and the fault clears with sound input;
//  - the impedance's damping cannot be designed (Lambda^-1 not positive definite, a NaN target,
//    the double diagonalization failing): level b is dropped, the avoidance is untouched;
//  - bad capacity / damping parameters through the C++ API are rejected.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "controller/cartesian_impedance.hpp"
#include "controller/double_diagonalization.hpp"
#include "controller/torque_law.hpp"
#include "law_fixture.hpp"
#include "services/model/dynamics.hpp"

using namespace tauguard;
using namespace tauguard::controller;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct LawSetup {
  test::TestRobot robot = test::loadTwoArmRobot();
  Config config;
  Eigen::VectorXd q, qd;
  Targets targets;
  std::vector<ContactPair> pairs;
  LawSetup() {
    const auto& m = robot.model;
    config.cartesian.link = robot.tcp;
    config.joint_limits.enabled = false;
    q = Eigen::VectorXd::Zero(m.nv);
    for (int k = 0; k < m.nv; ++k) {
      const auto& j = m.joints[static_cast<std::size_t>(k)];
      q[k] = j.continuous ? 0.1 : 0.5 * (j.lower + j.upper) + 0.05 * (j.upper - j.lower);
    }
    qd = Eigen::VectorXd::LinSpaced(m.nv, -0.3, 0.4);
    model::Data md(m);
    model::forwardKinematics(m, md, q);
    const model::SE3 X = model::linkPlacement(m, md, m.linkIndex(robot.tcp));
    targets.cartesian.p = X.p + Eigen::Vector3d(0.1, -0.05, 0.05);
    targets.cartesian.R = X.R;
    const auto& [a, b] = robot.link_pairs[0];
    test::SpherePair sp{m.linkIndex(a), m.linkIndex(b), Eigen::Vector3d::Zero(),
                        Eigen::Vector3d::Zero(), 0.0};
    pairs.push_back(test::makeContact(m, md, sp));
    pairs[0].distance = 0.07;  // inside d0 and the transition: repels and projects
  }
};

/// A movable body without children.
int leafBody(const model::Model& m) {
  for (int k = m.nv - 1; k >= 0; --k) {
    bool has_child = false;
    for (int j = 0; j < m.nv; ++j)
      has_child = has_child || m.parent[static_cast<std::size_t>(j)] == k;
    if (!has_child) return k;
  }
  throw std::runtime_error("no leaf body");
}

}  // namespace

TEST(LawFaults, SingularInertiaAnswersWithTheSafeTorque) {
  LawSetup S;
  // A moving body without mass or inertia: M(q) has a zero row, not positive definite.
  model::Model massless = S.robot.model;
  const int leaf = leafBody(massless);
  massless.inertia[static_cast<std::size_t>(leaf)] = model::Inertia{};
  S.config.safe_joint_damping = 3.0;
  LawData d(massless, S.config);
  const Eigen::VectorXd& tau = step(massless, S.config, d, S.q, S.qd, S.pairs, S.targets);
  EXPECT_EQ(d.faults, kInertiaNotPositiveDefinite);
  EXPECT_TRUE(d.safeTorque());
  EXPECT_EQ(d.inertia_fault_cycles, 1U);
  model::Data md(massless);
  model::computeAll(massless, md, S.q, S.qd);
  ASSERT_TRUE(md.g.allFinite());
  EXPECT_TRUE(tau.isApprox(md.g - 3.0 * S.qd, 1e-14)) << (tau - (md.g - 3.0 * S.qd)).norm();
  EXPECT_EQ(d.n_pairs, 0);  // no reflected mass, no damping: no pair is used
  EXPECT_TRUE(d.tau_coll.isZero(0));
  EXPECT_TRUE(d.tau_b.isZero(0));
  EXPECT_EQ(d.r_sec, 0.0);
  EXPECT_FALSE(d.Minv.allFinite());  // no M^-1 to reuse
  // Without gravity compensation the safe torque is the damping alone.
  Config no_g = S.config;
  no_g.gravity_compensation = false;
  LawData d2(massless, no_g);
  step(massless, no_g, d2, S.q, S.qd, S.pairs, S.targets);
  EXPECT_TRUE(d2.tau_cmd.isApprox(-3.0 * S.qd, 1e-15));
}

TEST(LawFaults, NonFiniteInertiaIsNotMissedAndClearsWithSoundInput) {
  LawSetup S;
  const auto& m = S.robot.model;
  LawData d(m, S.config), fresh(m, S.config);
  // A sound cycle first: its M^-1 must not survive into the faulty one.
  step(m, S.config, d, S.q, S.qd, S.pairs, S.targets);
  ASSERT_EQ(d.faults, kLawFaultNone);
  Eigen::VectorXd q_nan = S.q;
  q_nan[2] = kNaN;  // M(q) is NaN; Eigen's Cholesky alone would report success
  step(m, S.config, d, q_nan, S.qd, S.pairs, S.targets);
  EXPECT_EQ(d.faults, kInertiaNotPositiveDefinite);
  EXPECT_EQ(d.inertia_fault_cycles, 1U);
  EXPECT_EQ(d.n_pairs, 0);
  EXPECT_FALSE(d.Minv.allFinite());
  // Back to sound input: the full law again, equal to a law that never saw the fault.
  const Eigen::VectorXd tau = step(m, S.config, d, S.q, S.qd, S.pairs, S.targets);
  const Eigen::VectorXd& tau_fresh = step(m, S.config, fresh, S.q, S.qd, S.pairs, S.targets);
  EXPECT_EQ(d.faults, kLawFaultNone);
  EXPECT_EQ(d.inertia_fault_cycles, 1U);
  EXPECT_EQ(d.n_pairs, 1);
  EXPECT_TRUE(tau.isApprox(tau_fresh, 1e-14));
}

TEST(LawFaults, ImpedanceFailureDropsLevelBAndKeepsTheAvoidance) {
  LawSetup S;
  const auto& m = S.robot.model;
  S.config.posture.enabled = true;
  const Eigen::VectorXd q_posture = S.q;
  S.targets.q_posture = &q_posture;
  LawData d(m, S.config);
  step(m, S.config, d, S.q, S.qd, S.pairs, S.targets);
  ASSERT_EQ(d.faults, kLawFaultNone);
  ASSERT_GT(d.tau_b.norm(), 1.0);
  const Eigen::VectorXd tau_coll_sound = d.tau_coll;
  Targets bad = S.targets;
  bad.cartesian.p.x() = kNaN;
  const Eigen::VectorXd& tau = step(m, S.config, d, S.q, S.qd, S.pairs, bad);
  EXPECT_EQ(d.faults, kImpedanceFailed);
  EXPECT_FALSE(d.safeTorque());
  EXPECT_EQ(d.impedance_fault_cycles, 1U);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_TRUE(d.tau_imp.isZero(0));
  EXPECT_TRUE(d.tau_posture.isZero(0));  // its null space is the impedance's: dropped too
  EXPECT_TRUE(d.tau_b.isZero(0));
  EXPECT_EQ(d.r_sec, 0.0);
  EXPECT_TRUE(d.cartesian.D.isZero(0));
  // The avoidance does not depend on the impedance: same tau_coll, tau_cmd = g + tau_coll.
  ASSERT_EQ(d.n_pairs, 1);
  EXPECT_TRUE(d.tau_coll.isApprox(tau_coll_sound, 1e-14));
  EXPECT_GT(d.tau_coll.norm(), 0.0);
  EXPECT_TRUE(tau.isApprox(d.model_data.g + d.tau_coll, 1e-14));
  step(m, S.config, d, S.q, S.qd, S.pairs, S.targets);
  EXPECT_EQ(d.faults, kLawFaultNone);
  EXPECT_GT(d.tau_b.norm(), 1.0);
}

TEST(LawFaults, ImpedanceReportsAnIndefiniteOrNonFiniteInverseInertia) {
  LawSetup S;
  const auto& m = S.robot.model;
  model::Data md(m);
  model::computeAll(m, md, S.q, S.qd);
  const int tcp = m.linkIndex(S.robot.tcp);
  CartesianImpedanceData data(m.nv);
  Eigen::VectorXd tau = Eigen::VectorXd::Constant(m.nv, 7.0);
  CartesianImpedanceParams p;
  p.link = S.robot.tcp;
  const Eigen::MatrixXd Minv = md.M.inverse();
  ASSERT_TRUE(cartesianImpedance(m, md, Minv, tcp, p, S.targets.cartesian, S.qd, data, tau));
  EXPECT_GT(data.D.norm(), 0.0);
  const Eigen::MatrixXd indefinite = -Minv,
                        not_finite = Eigen::MatrixXd::Constant(m.nv, m.nv, kNaN);
  for (const Eigen::MatrixXd* bad : {&indefinite, &not_finite}) {
    tau.setConstant(7.0);
    EXPECT_FALSE(cartesianImpedance(m, md, *bad, tcp, p, S.targets.cartesian, S.qd, data, tau));
    EXPECT_TRUE(tau.isZero(0));
    EXPECT_TRUE(data.D.isZero(0));  // reported, not a silent D = 0 with a stiffness torque
  }
}

TEST(LawFaults, DoubleDiagonalizationRejectsNonFiniteAndIndefiniteMass) {
  SquareMatrix<6> K = SquareMatrix<6>::Identity() * 100.0, D;
  SquareMatrix<6> M = SquareMatrix<6>::Identity();
  ASSERT_TRUE(doubleDiagonalization<6>(M, K, 0.7, D));
  M(2, 2) = -1.0;
  D.setConstant(5.0);
  EXPECT_FALSE(doubleDiagonalization<6>(M, K, 0.7, D));
  EXPECT_TRUE(D.isZero(0));
  M = SquareMatrix<6>::Identity();
  M(3, 3) = kNaN;  // Eigen's Cholesky does not flag NaN by itself
  D.setConstant(5.0);
  EXPECT_FALSE(doubleDiagonalization<6>(M, K, 0.7, D));
  EXPECT_TRUE(D.isZero(0));
  M = SquareMatrix<6>::Identity();
  K(0, 1) = K(1, 0) = kNaN;
  EXPECT_FALSE(doubleDiagonalization<6>(M, K, 0.7, D));
}

TEST(LawFaults, SafeJointDampingMustBeFiniteAndNonNegative) {
  const test::TestRobot robot = test::loadTwoArmRobot();
  for (const double bad : {-1.0, kNaN, std::numeric_limits<double>::infinity()}) {
    Config c;
    c.cartesian.link = robot.tcp;
    c.safe_joint_damping = bad;
    EXPECT_THROW(LawData(robot.model, c), std::invalid_argument) << bad;
  }
}

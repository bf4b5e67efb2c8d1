// Exp. #1 (Sec. II-D, Table I, Fig. 6) on justin19, in process; the brakes it needs.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>

#include "services/collision/collision_model.hpp"
#include "apps/experiments/humanoid.hpp"
#include "robot_bridge/mujoco_robot.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"

using namespace tauguard;
using namespace tauguard::experiments;

class ExperimentExp1 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { data_ = new Exp1Data(computeExp1()); }
  static void TearDownTestSuite() { delete data_; }
  static Exp1Data* data_;
};
Exp1Data* ExperimentExp1::data_ = nullptr;

TEST_F(ExperimentExp1, SameInitialKineticEnergyInEveryRun) {
  ASSERT_EQ(data_->runs.size(), 4u);
  for (const auto& r : data_->runs)
    EXPECT_NEAR(r.kinetic_energy0, data_->params.kinetic_energy, 1e-9);
  EXPECT_EQ(data_->locked_joints.size(), 12u);  // 19 joints, the left arm's 7 free
}

TEST_F(ExperimentExp1, NoContact) {
  for (const auto& r : data_->runs) {
    SCOPED_TRACE(r.zeta);
    EXPECT_GT(r.min_hand_distance, 0.0);
    EXPECT_GT(r.min_any_distance, 0.0);
    EXPECT_EQ(r.mujoco_contacts, 0);
    EXPECT_LT(r.min_hand_distance, 0.15);  // the hand-hand field was penetrated
    EXPECT_TRUE(r.entered && r.left) << "the field pushes the hand out again";
    EXPECT_EQ(r.overflow_cycles, 0)
        << "every pair in range is used (n_p = 35 suffices, as in the paper)";
  }
}

TEST_F(ExperimentExp1, PenetrationShrinksWithDamping) {
  for (std::size_t i = 1; i < data_->runs.size(); ++i)
    EXPECT_GT(data_->runs[i].min_hand_distance, data_->runs[i - 1].min_hand_distance)
        << "zeta " << data_->runs[i].zeta;
}

// zeta = 0: every field is conservative and nothing else acts on the braked arm (gravity
// compensated exactly, no joint damping, no other task), so T + sum V is constant.
TEST_F(ExperimentExp1, NoEnergyTakenOutWithoutDamping) {
  const auto& u = data_->runs.front();
  EXPECT_LE(u.energy_drift, 0.01 * u.kinetic_energy0);
  EXPECT_NEAR(u.rebound_kinetic_energy, u.impact_kinetic_energy, 0.05 * u.impact_kinetic_energy);
  EXPECT_NEAR(u.dissipated_energy, 0.0, 1e-12);  // the pair does no damping work
  for (std::size_t i = 1; i < data_->runs.size(); ++i) {
    EXPECT_GT(data_->runs[i].dissipated_energy, 0.0);
    EXPECT_GT(data_->runs[i].energy_loss, 0.5 * u.kinetic_energy0)
        << "damping takes most of the throw";
  }
}

// Issue 6: "at zeta = 0 the rebound speed is within 10 % of the impact speed". The arm's speed
// is its kinetic energy as the RMS speed over its mass (Exp1Run); the rate of the hand distance
// is not conserved by a 7-DOF encounter with a soft field and is only reported.
TEST_F(ExperimentExp1, ReboundAtZeroDampingWithinTenPercentOfImpact) {
  const auto& u = data_->runs.front();
  ASSERT_GT(u.impact_speed, 0.0);
  EXPECT_NEAR(u.rebound_speed, u.impact_speed, 0.1 * u.impact_speed);
  EXPECT_NEAR(u.impact_speed, std::sqrt(2 * u.impact_kinetic_energy / u.arm_mass), 1e-12);
}

TEST_F(ExperimentExp1, ReboundDecreasesWithDamping) {
  for (std::size_t i = 1; i < data_->runs.size(); ++i)
    EXPECT_LT(data_->runs[i].rebound_speed, data_->runs[i - 1].rebound_speed)
        << "zeta " << data_->runs[i].zeta;
  EXPECT_LT(data_->runs.back().rebound_speed, 0.5 * data_->runs.front().rebound_speed);
}

// Footnote 5: the energies absorbed by the hand-hand field deviate by < 12 % between the runs.
TEST_F(ExperimentExp1, AbsorbedEnergyAboutEqual) {
  double lo = 1e9, hi = 0;
  for (const auto& r : data_->runs) {
    lo = std::min(lo, r.absorbed_energy);
    hi = std::max(hi, r.absorbed_energy);
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LT((hi - lo) / hi, 0.12);
}

// The brakes (MujocoRobot::lockJoints): the locked joints stay exactly at their position at rest
// and the free arm moves with the braked robot's dynamics M_ff q''_f = tau_f - c_f - g_f.
TEST(Brakes, FreeArmMovesWithTheBrakedRobotsDynamics) {
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  const model::Model& m = setup.model;
  bridge::MujocoRobot sim(setup.urdf_path, 0.001);
  sim.configure(m);
  std::vector<int> locked, free;
  for (int k = 0; k < m.nv; ++k)
    (m.joints[static_cast<std::size_t>(k)].name.rfind("left_arm_joint_", 0) == 0 ? free : locked)
        .push_back(k);
  Eigen::VectorXd q0 = Eigen::VectorXd::LinSpaced(m.nv, -0.3, 0.3),
                  dq0 = Eigen::VectorXd::Zero(m.nv);
  for (const int k : free) dq0[k] = 0.3 + 0.1 * k;
  sim.lockJoints(locked, q0);
  sim.setState(
      q0, Eigen::VectorXd::Constant(m.nv, 0.5));  // the brakes override the locked joints' values
  Eigen::VectorXd q(m.nv), qd(m.nv), tm(m.nv);
  sim.read(q, qd, tm);
  for (const int k : locked) {
    EXPECT_EQ(q[k], q0[k]);
    EXPECT_EQ(qd[k], 0.0);
  }
  sim.setState(q0, dq0);
  model::Data md(m);
  const auto nf = static_cast<Eigen::Index>(free.size());
  for (int step = 0; step < 100;
       ++step) {  // 0.1 s: far from the joint limits (MuJoCo's limit constraints would act)
    sim.read(q, qd, tm);
    model::computeAll(m, md, q, qd);  // M, g, c of this state (locked joints at rest)
    Eigen::VectorXd tau =
        md.g + 2.0 * Eigen::VectorXd::LinSpaced(
                         m.nv, -1.0, 1.0);  // locked joints get torques too: the brakes take them
    sim.write(tau);
    Eigen::VectorXd q1(m.nv), qd1(m.nv);
    sim.read(q1, qd1, tm);
    Eigen::MatrixXd Mff(nf, nf);
    Eigen::VectorXd rhs(nf), acc(nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      const int i = free[static_cast<std::size_t>(a)];
      rhs[a] = tau[i] - md.c[i] - md.g[i];
      acc[a] = (qd1[i] - qd[i]) / 0.001;
      for (Eigen::Index b = 0; b < nf; ++b) Mff(a, b) = md.M(i, free[static_cast<std::size_t>(b)]);
    }
    const Eigen::VectorXd expected = Mff.ldlt().solve(rhs);
    ASSERT_LE((acc - expected).norm(), 1e-6 * (1.0 + expected.norm())) << "step " << step;
    for (const int k : locked) {
      ASSERT_EQ(q1[k], q0[k]);
      ASSERT_EQ(qd1[k], 0.0);
    }
  }
  sim.lockJoints({}, q0);  // released: the former locked joints move again
  sim.write(Eigen::VectorXd::Zero(m.nv));
  sim.read(q, qd, tm);
  EXPECT_NE(qd[locked.front()], 0.0);
}

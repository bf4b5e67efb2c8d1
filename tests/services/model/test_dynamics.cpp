// Identities that relate the independent algorithms (CRBA, RNEA, composite gravity) on every
// robot, TALOS included (MuJoCo refuses it), and the no-allocation rule of the model update.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/robots.hpp"

namespace tauguard {
namespace {

class DynamicsIdentities : public ::testing::TestWithParam<test::RobotFile> {};

TEST_P(DynamicsIdentities, RneaEqualsMassMatrixTimesAccelerationPlusBias) {
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m), data2(m);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const Eigen::VectorXd qd = test::randomVector(m.nv, 2.0, rng);
    const Eigen::VectorXd qdd = test::randomVector(m.nv, 5.0, rng);
    model::computeAll(m, data, q, qd);
    model::forwardKinematics(m, data2, q);
    const Eigen::VectorXd tau = model::rnea(m, data2, qd, qdd, true);
    const Eigen::VectorXd expected = data.M * qdd + data.c + data.g;
    ASSERT_LE((tau - expected).norm(), 1e-10 * std::max(1.0, expected.norm())) << GetParam().name;
    // Gravity alone: RNEA at rest equals the composite-mass gravity of crba and computeGravity.
    const Eigen::VectorXd g_rnea = model::rnea(m, data2, Eigen::VectorXd::Zero(m.nv), Eigen::VectorXd::Zero(m.nv), true);
    ASSERT_LE((g_rnea - data.g).norm(), 1e-10 * std::max(1.0, g_rnea.norm()));
    ASSERT_LE((model::computeGravity(m, data2) - data.g).norm(), 1e-10 * std::max(1.0, g_rnea.norm()));
    // M symmetric positive definite.
    ASSERT_LE((data.M - data.M.transpose()).norm(), 1e-14 * data.M.norm());
    Eigen::LLT<Eigen::MatrixXd> llt(data.M);
    ASSERT_EQ(llt.info(), Eigen::Success) << GetParam().name << ": M not positive definite";
  }
}

// The kinetic energy 1/2 qd^T M qd changes at the rate qd^T (tau - g) for the motion that tau
// produces (power balance); with qdd = M^-1 (tau - c - g) this checks c against M's
// configuration dependence: d/dt(1/2 qd^T M qd) = qd^T M qdd + 1/2 qd^T Mdot qd.
TEST_P(DynamicsIdentities, PowerBalanceHolds) {
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m), dp(m), dm(m);
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const Eigen::VectorXd qd = test::randomVector(m.nv, 1.0, rng);
    const Eigen::VectorXd tau = test::randomVector(m.nv, 3.0, rng);
    model::computeAll(m, data, q, qd);
    const Eigen::VectorXd qdd = data.M.llt().solve(tau - data.c - data.g);
    // Energy E = T + U along the trajectory; dE/dt must equal qd^T tau.
    auto energy = [&](model::Data& d, const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
      model::computeAll(m, d, qq, vv);
      double U = 0;
      for (int k = 0; k < m.nv; ++k) U -= d.m_w[k] * m.gravity.dot(d.h_w[k] / std::max(d.m_w[k], 1e-300));
      return 0.5 * vv.dot(d.M * vv) + U;
    };
    const double Ep = energy(dp, q + h * qd, qd + h * qdd);
    const double Em = energy(dm, q - h * qd, qd - h * qdd);
    const double dEdt = (Ep - Em) / (2 * h);
    ASSERT_NEAR(dEdt, qd.dot(tau), 1e-5 * std::max(1.0, std::abs(qd.dot(tau)))) << GetParam().name;
  }
}

TEST_P(DynamicsIdentities, ModelUpdateAllocatesNothing) {
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m);
  std::mt19937 rng(9);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng);
  const Eigen::VectorXd qd = test::randomVector(m.nv, 1.0, rng);
  const Eigen::VectorXd qdd = test::randomVector(m.nv, 1.0, rng);
  model::Matrix6X J(6, m.nv);
  model::Matrix3X Jp(3, m.nv);
  Eigen::RowVectorXd row(m.nv);
  test::AllocationCounter::start();
  model::computeAll(m, data, q, qd);
  model::rnea(m, data, qd, qdd);
  model::computeGravity(m, data);
  model::linkJacobian(m, data, static_cast<int>(m.links.size()) - 1, J);
  model::pointJacobian(m, data, static_cast<int>(m.links.size()) - 1, model::Vector3(0.1, 0.2, 0.3), Jp);
  model::addDirectionalJacobian(m, data, m.nv - 1, model::Vector3(0.1, 0.2, 0.3), model::Vector3::UnitX(), 1.0, row);
  const long allocations = test::AllocationCounter::stop();
  EXPECT_EQ(allocations, 0) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Robots, DynamicsIdentities, ::testing::ValuesIn(test::allRobots()),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(AllocationCounter, SeesEigenAllocations) {
  // The counter must be able to fail: a dynamic Eigen temporary is counted.
  test::AllocationCounter::start();
  Eigen::VectorXd v = Eigen::VectorXd::Ones(100);
  const long n = test::AllocationCounter::stop();
  EXPECT_GE(n, 1);
  EXPECT_EQ(v.size(), 100);
}

}  // namespace
}  // namespace tauguard

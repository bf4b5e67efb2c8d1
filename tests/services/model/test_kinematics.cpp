// Jacobians against finite differences of the forward kinematics, on every robot.
#include <gtest/gtest.h>

#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/robots.hpp"

namespace tauguard {
namespace {

using model::Matrix3X;
using model::Matrix6X;
using model::Vector3;

Vector3 rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

class KinematicsFD : public ::testing::TestWithParam<test::RobotFile> {};

TEST_P(KinematicsFD, LinkJacobiansMatchFiniteDifferences) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m), data_fd(m);
  std::mt19937 rng(7);
  const double eps = 1e-6;
  Matrix6X J(6, m.nv), J_fd(6, m.nv);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    model::forwardKinematics(m, data, q);
    for (int link = 0; link < static_cast<int>(m.links.size()); ++link) {
      model::linkJacobian(m, data, link, J);
      const model::SE3 X0 = model::linkPlacement(m, data, link);
      for (int k = 0; k < m.nv; ++k) {
        Eigen::VectorXd qp = q, qm = q;
        qp[k] += eps;
        qm[k] -= eps;
        model::forwardKinematics(m, data_fd, qp);
        const model::SE3 Xp = model::linkPlacement(m, data_fd, link);
        model::forwardKinematics(m, data_fd, qm);
        const model::SE3 Xm = model::linkPlacement(m, data_fd, link);
        J_fd.col(k).head<3>() = (Xp.p - Xm.p) / (2 * eps);
        J_fd.col(k).tail<3>() = rotationLog(Xp.R * Xm.R.transpose()) / (2 * eps);
      }
      ASSERT_LE((J - J_fd).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, J.cwiseAbs().maxCoeff()))
          << GetParam().name << " link " << m.links[link].name << "\nanalytic\n"
          << J << "\nfd\n"
          << J_fd;
      (void)X0;
    }
  }
}

TEST_P(KinematicsFD, PointJacobianInLinkFrameMatchesFiniteDifferences) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m), data_fd(m);
  std::mt19937 rng(11);
  const double eps = 1e-6;
  Matrix3X J(3, m.nv), J_fd(3, m.nv);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const int link =
        std::uniform_int_distribution<int>(0, static_cast<int>(m.links.size()) - 1)(rng);
    const Vector3 p_link = test::randomVector(3, 0.3, rng);
    model::forwardKinematics(m, data, q);
    model::pointJacobian(m, data, link, p_link, J);
    for (int k = 0; k < m.nv; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += eps;
      qm[k] -= eps;
      model::forwardKinematics(m, data_fd, qp);
      const Vector3 xp = model::pointPosition(m, data_fd, link, p_link);
      model::forwardKinematics(m, data_fd, qm);
      J_fd.col(k) = (xp - model::pointPosition(m, data_fd, link, p_link)) / (2 * eps);
    }
    ASSERT_LE((J - J_fd).cwiseAbs().maxCoeff(), 1e-7)
        << GetParam().name << " link " << m.links[link].name;
  }
}

// Paper, remark under Eq. (5): for two points on different chains, only the joints after the
// branch-off point change their distance. d(q) = |x_b - x_a| by finite differences equals
// e^T (J_x,b - J_x,a); the columns of shared joints vanish; and the restricted rows
// (addDirectionalJacobian with first_body = branchOff) give the same row.
TEST_P(KinematicsFD, DistanceGradientIsRelativeJacobianAfterBranchOff) {
  TAUGUARD_SKIP_WITHOUT_SHARED(GetParam().path);
  const model::Model m = model::loadUrdfFile(GetParam().path);
  model::Data data(m), data_fd(m);
  std::mt19937 rng(13);
  const double eps = 1e-6;
  Matrix3X Ja(3, m.nv), Jb(3, m.nv);
  Eigen::RowVectorXd row(m.nv), grad_fd(m.nv);
  int checked = 0, shared_columns = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int la = std::uniform_int_distribution<int>(0, static_cast<int>(m.links.size()) - 1)(rng);
    const int lb = std::uniform_int_distribution<int>(0, static_cast<int>(m.links.size()) - 1)(rng);
    const int ba = m.links[la].body, bb = m.links[lb].body;
    if (ba == bb) continue;
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const Vector3 pa = test::randomVector(3, 0.1, rng), pb = test::randomVector(3, 0.1, rng);
    model::forwardKinematics(m, data, q);
    const Vector3 xa = model::pointPosition(m, data, la, pa),
                  xb = model::pointPosition(m, data, lb, pb);
    const double d = (xb - xa).norm();
    if (d < 1e-3) continue;
    const Vector3 e = (xb - xa) / d;
    model::pointJacobian(m, data, la, pa, Ja);
    model::pointJacobian(m, data, lb, pb, Jb);
    const Eigen::RowVectorXd rel = e.transpose() * (Jb - Ja);
    const int branch = m.branchOff(ba, bb);
    row.setZero();
    model::addDirectionalJacobian(m, data, bb, xb, e, +1.0, row, branch);
    model::addDirectionalJacobian(m, data, ba, xa, e, -1.0, row, branch);
    for (int k = 0; k < m.nv; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += eps;
      qm[k] -= eps;
      model::forwardKinematics(m, data_fd, qp);
      const double dp =
          (model::pointPosition(m, data_fd, lb, pb) - model::pointPosition(m, data_fd, la, pa))
              .norm();
      model::forwardKinematics(m, data_fd, qm);
      const double dm =
          (model::pointPosition(m, data_fd, lb, pb) - model::pointPosition(m, data_fd, la, pa))
              .norm();
      grad_fd[k] = (dp - dm) / (2 * eps);
    }
    ASSERT_LE((rel - grad_fd).cwiseAbs().maxCoeff(), 1e-7) << GetParam().name;
    ASSERT_LE((row - grad_fd).cwiseAbs().maxCoeff(), 1e-7) << GetParam().name;
    for (int k = branch; k >= 0; k = m.parent[k]) {
      EXPECT_NEAR(rel[k], 0.0, 1e-12)
          << "shared joint " << m.joints[k].name << " changes the distance";
      EXPECT_EQ(row[k], 0.0);
      ++shared_columns;
    }
    ++checked;
  }
  EXPECT_GE(checked, 20);
  (void)shared_columns;
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicsFD, ::testing::ValuesIn(test::allRobots()),
                         [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace tauguard

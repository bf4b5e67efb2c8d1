// Pair Jacobians (5), (6), (16): gradient check of the distance between link-fixed points
// against finite differences; shared joints have a vanishing relative row; reflected masses
// (18) and pair damping (22), including immobile points.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>
#include <tuple>

#include "controller/collision_torque.hpp"
#include "controller/double_diagonalization.hpp"
#include "controller/reflected_mass.hpp"
#include "law_fixture.hpp"
#include "services/model/dynamics.hpp"

using namespace tauguard;
using namespace tauguard::controller;

namespace {

Eigen::VectorXd randomConfiguration(const model::Model& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 0.9);
  Eigen::VectorXd q(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const auto& j = m.joints[static_cast<std::size_t>(k)];
    q[k] = j.continuous ? 2 * u(rng) - 1 : j.lower + u(rng) * (j.upper - j.lower);
  }
  return q;
}

double pointDistance(const model::Model& m, model::Data& d, const Eigen::VectorXd& q, int la,
                     const Eigen::Vector3d& pa, int lb, const Eigen::Vector3d& pb) {
  model::forwardKinematics(m, d, q);
  return (model::pointPosition(m, d, lb, pb) - model::pointPosition(m, d, la, pa)).norm();
}

}  // namespace

TEST(CollisionTorque, DistanceGradientEqualsRelativeJacobianRow) {
  const auto robot = test::loadTwoArmRobot();
  const auto& m = robot.model;
  model::Data d(m);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  // All pairs of links on different bodies, including links on one chain (shared joints).
  std::vector<std::pair<int, int>> lp;
  for (int a = 0; a < static_cast<int>(m.links.size()); ++a)
    for (int b = a + 1; b < static_cast<int>(m.links.size()); ++b)
      if (m.links[static_cast<std::size_t>(a)].body != m.links[static_cast<std::size_t>(b)].body)
        lp.push_back({a, b});
  ASSERT_GT(lp.size(), 10u);
  int checked = 0, with_shared = 0;
  for (std::size_t t = 0; t < lp.size(); t += 3) {
    const auto [la, lb] = lp[t];
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    test::SpherePair s{la, lb, Eigen::Vector3d(u(rng), u(rng), u(rng)),
                       Eigen::Vector3d(u(rng), u(rng), u(rng)), 0.0};
    model::forwardKinematics(m, d, q);
    const ContactPair p = test::makeContact(m, d, s);
    if (p.distance < 1e-3) continue;
    Eigen::RowVectorXd Ji(m.nv), Jj(m.nv);
    pairJacobians(m, d, p, Ji, Jj);
    const Eigen::RowVectorXd Jrel = Jj - Ji;
    // central finite differences of the point distance
    Eigen::RowVectorXd fd(m.nv);
    const double h = 1e-6;
    for (int k = 0; k < m.nv; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      fd[k] = (pointDistance(m, d, qp, la, s.c_a, lb, s.c_b) -
               pointDistance(m, d, qm, la, s.c_a, lb, s.c_b)) /
              (2 * h);
    }
    EXPECT_TRUE((fd - Jrel).isZero(1e-6))
        << m.links[static_cast<std::size_t>(la)].name << " - "
        << m.links[static_cast<std::size_t>(lb)].name << "\nfd   " << fd << "\nJrel " << Jrel;
    // Shared joints: with the full point Jacobians (independent of addDirectionalJacobian),
    // e^T (J_x,j - J_x,i) vanishes on every joint at or above the branch-off body.
    model::forwardKinematics(m, d, q);
    model::Matrix3X Ja(3, m.nv), Jb(3, m.nv);
    model::pointJacobianWorld(m, d, p.body_a, p.point_a, Ja);
    model::pointJacobianWorld(m, d, p.body_b, p.point_b, Jb);
    const Eigen::RowVectorXd full = p.normal.transpose() * (Jb - Ja);
    EXPECT_TRUE((full - Jrel).isZero(1e-9));
    const int bo = (p.body_a >= 0 && p.body_b >= 0) ? m.branchOff(p.body_a, p.body_b) : -1;
    for (int k = bo; k >= 0; k = m.parent[static_cast<std::size_t>(k)]) {
      EXPECT_NEAR(full[k], 0.0, 1e-12) << "shared joint " << k;
      EXPECT_EQ(Ji[k], 0.0);
      EXPECT_EQ(Jj[k], 0.0);
      // ... while each point alone does move along e with that joint (the test is not void)
      if (std::abs((p.normal.transpose() * Ja.col(k))(0)) > 1e-3) ++with_shared;
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_GT(with_shared, 5);
}

TEST(CollisionTorque, ReflectedMassAndImmobilePoints) {
  const auto robot = test::loadTwoArmRobot();
  const auto& m = robot.model;
  model::Data d(m);
  std::mt19937 rng(2);
  const Eigen::VectorXd q = randomConfiguration(m, rng), qd = Eigen::VectorXd::Zero(m.nv);
  model::computeAll(m, d, q, qd);
  Eigen::MatrixXd Minv(m.nv, m.nv);
  ASSERT_TRUE(model::inverseInertia(m, d, Minv));
  EXPECT_TRUE((Minv * d.M - Eigen::MatrixXd::Identity(m.nv, m.nv)).isZero(1e-9));
  // (18) against the reflected mass from the constrained kinetic energy: the minimum of
  // 1/2 qd^T M qd subject to J qd = 1 is 1/2 M_d,i.
  const int la = m.linkIndex(robot.link_pairs[0].first),
            lb = m.linkIndex(robot.link_pairs[0].second);
  ASSERT_GE(la, 0);
  ASSERT_GE(lb, 0);
  test::SpherePair s{la, lb, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0};
  ContactPair p = test::makeContact(m, d, s);
  Eigen::RowVectorXd Ji(m.nv), Jj(m.nv);
  pairJacobians(m, d, p, Ji, Jj);
  Eigen::VectorXd w(m.nv);
  const double minv = inverseReflectedMass(Minv, Ji, w);
  const Eigen::VectorXd qd_min = d.M.ldlt().solve(Ji.transpose()) / minv;  // minimiser
  EXPECT_NEAR((Ji * qd_min)(0), 1.0, 1e-9);
  EXPECT_NEAR(qd_min.dot(d.M * qd_min), 1.0 / minv, 1e-9 / minv);
  // A point on the base: infinite mass, no NaN, damping from the mobile point alone.
  p.body_a = -1;
  pairJacobians(m, d, p, Ji, Jj);
  EXPECT_TRUE(Ji.isZero(0));
  const double mi = inverseReflectedMass(Minv, Ji, w), mj = inverseReflectedMass(Minv, Jj, w);
  EXPECT_EQ(mi, 0.0);
  Eigen::Matrix2d D;
  pairDamping(mi, mj, 600.0, 0.5, D);
  EXPECT_TRUE(D.allFinite());
  EXPECT_NEAR(D(1, 1), scalarDamping(1.0 / mj, 600.0, 0.5), 1e-12);
  // Continuity of the limit: a very heavy but mobile point gives (nearly) the same damping.
  Eigen::Matrix2d Dh;
  pairDamping(1e-9, mj, 600.0, 0.5, Dh);
  EXPECT_NEAR(Dh(1, 1), D(1, 1), 1e-4 * D(1, 1));
  Eigen::Matrix2d D0;
  pairDamping(0.0, 0.0, 600.0, 0.5, D0);
  EXPECT_TRUE(D0.isZero(0));
}

TEST(CollisionTorque, PairDampingEqualsGenericDoubleDiagonalization) {
  for (auto [mi, mj, k, z] : {std::tuple{0.7, 3.1, 600.0, 0.5}, std::tuple{12.0, 0.4, 20.0, 1.0},
                              std::tuple{2.0, 2.0, 1e4, 0.3}}) {
    Eigen::Matrix2d D, Dref, M = Eigen::Vector2d(mi, mj).asDiagonal(), K;
    K << k, -k, -k, k;
    pairDamping(1.0 / mi, 1.0 / mj, k, z, D);
    ASSERT_TRUE(doubleDiagonalization<2>(M, K, z, Dref));
    EXPECT_TRUE(D.isApprox(Dref, 1e-10)) << D << "\n" << Dref;
  }
  Eigen::Matrix2d D;
  pairDamping(1.0, 1.0, 0.0, 0.5, D);  // outside the field: no stiffness, no damping
  EXPECT_TRUE(D.isZero(0));
}

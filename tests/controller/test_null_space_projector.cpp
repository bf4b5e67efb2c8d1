// Pair projectors (42)-(44), property (46), relative form, rank-deficient continuity,
// classical (24)-(31) reference.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

#include "controller/classical_projection.hpp"
#include "controller/null_space_projector.hpp"

using namespace tauguard::controller;

namespace {

Eigen::MatrixXd projectorMatrix(const Eigen::MatrixXd& V, const ProjectorDirections& dirs, int n) {
  Eigen::MatrixXd N(n, n);
  for (int c = 0; c < n; ++c) {
    Eigen::VectorXd x = Eigen::VectorXd::Unit(n, c);
    applyProjector(V, dirs, x);
    N.col(c) = x;
  }
  return N;
}

}  // namespace

TEST(NullSpaceProjector, TwoRowFormSatisfiesProperty46) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 0.5);
  const int n = 7;
  for (double a : {0.0, 0.37, 0.8, 1.0}) {
    Eigen::RowVectorXd Ji(n), Jj(n);
    for (int k = 0; k < n; ++k) {
      Ji[k] = g(rng);
      Jj[k] = g(rng);
    }
    Eigen::MatrixXd V(n, 2);
    ProjectorDirections dirs;
    pairProjectorTwoRow(Ji, Jj, a, RankShaping{}, V, dirs);
    ASSERT_EQ(dirs.count, 2);
    const Eigen::MatrixXd N = projectorMatrix(V, dirs, n);
    // Independent reference: full SVD of [J_i; J_j] (25).
    Eigen::MatrixXd J(2, n);
    J << Ji, Jj;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    EXPECT_NEAR(dirs.sigma[0], svd.singularValues()[0], 1e-12);
    EXPECT_NEAR(dirs.sigma[1], svd.singularValues()[1], 1e-12);
    for (int i = 0; i < n; ++i) {
      const Eigen::RowVectorXd vi = svd.matrixV().col(i).transpose();
      const double f = i < 2 ? (1.0 - a) : 1.0;  // Eq. (46)
      EXPECT_TRUE((vi * N - f * vi).isZero(1e-12)) << "a=" << a << " i=" << i;
    }
    // (44): the rows lie in span(v1, v2)
    EXPECT_TRUE((J - J * V * V.transpose()).isZero(1e-12));
    EXPECT_TRUE(N.isApprox(N.transpose()));
    if (a == 1.0) {  // no lower-level torque passes along the constraint
      for (int t = 0; t < 10; ++t) {
        Eigen::VectorXd x(n);
        for (int k = 0; k < n; ++k) x[k] = g(rng);
        applyProjector(V, dirs, x);
        EXPECT_TRUE((J * x).isZero(1e-12));
      }
    }
  }
}

TEST(NullSpaceProjector, RelativeFormSatisfiesProperty46) {
  const int n = 9;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.5);
  Eigen::RowVectorXd Jr(n);
  for (int k = 0; k < n; ++k) Jr[k] = g(rng);
  Eigen::MatrixXd V(n, 2);
  ProjectorDirections dirs;
  pairProjectorRelative(Jr, 0.6, RankShaping{}, V, dirs);
  ASSERT_EQ(dirs.count, 1);
  const Eigen::MatrixXd N = projectorMatrix(V, dirs, n);
  // (41): N = I - a J^T J / |J|^2
  const Eigen::MatrixXd Nref =
      Eigen::MatrixXd::Identity(n, n) - 0.6 * Jr.transpose() * Jr / Jr.squaredNorm();
  EXPECT_TRUE(N.isApprox(Nref, 1e-12));
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(Jr), Eigen::ComputeFullV);
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVectorXd vi = svd.matrixV().col(i).transpose();
    EXPECT_TRUE((vi * N - (i == 0 ? 0.4 : 1.0) * vi).isZero(1e-12));
  }
}

TEST(NullSpaceProjector, ImmobilePointGivesOneDirection) {
  const int n = 5;
  Eigen::RowVectorXd Ji = Eigen::RowVectorXd::Zero(n), Jj(n);
  Jj << 0.1, -0.3, 0.2, 0.05, 0.4;
  Eigen::MatrixXd V(n, 2);
  ProjectorDirections dirs;
  pairProjectorTwoRow(Ji, Jj, 1.0, RankShaping{}, V, dirs);
  ASSERT_EQ(dirs.count, 1);
  EXPECT_TRUE(V.col(0).isApprox(Jj.transpose().normalized()) ||
              V.col(0).isApprox(-Jj.transpose().normalized()));
  Eigen::MatrixXd Vz(n, 2);
  pairProjectorTwoRow(Ji, Ji, 1.0, RankShaping{}, Vz, dirs);
  EXPECT_EQ(dirs.count, 0);
}

TEST(NullSpaceProjector, RankLossIsContinuousButClassicalThresholdJumps) {
  // J_j = 0.7 J_i + t w: parallel rows at t = 0; sweep t through 0.
  const int n = 7;
  Eigen::RowVectorXd Ji(n), w(n);
  Ji << 0.3, -0.2, 0.5, 0.1, -0.4, 0.25, 0.15;
  w << -0.1, 0.4, 0.2, -0.3, 0.1, 0.5, -0.2;
  Eigen::VectorXd x0(n);
  x0 << 1.0, -2.0, 0.5, 3.0, -1.0, 0.7, 2.0;
  const RankShaping rank{1e-3, 1e-2};
  const double dt = 1e-5;
  double max_step_shaped = 0.0, max_step_classical = 0.0;
  Eigen::VectorXd prev_s, prev_c;
  for (double t = -0.03; t <= 0.03; t += dt) {
    const Eigen::RowVectorXd Jj = 0.7 * Ji + t * w;
    Eigen::MatrixXd V(n, 2);
    ProjectorDirections dirs;
    pairProjectorTwoRow(Ji, Jj, 1.0, rank, V, dirs);
    Eigen::VectorXd xs = x0;
    applyProjector(V, dirs, xs);
    Eigen::MatrixXd J(2, n);
    J << Ji, Jj;
    const Eigen::VectorXd xc =
        classicalProjectorMatrix(J, rank.sigma_hi) * x0;  // hard rank threshold (31)
    if (prev_s.size()) {
      max_step_shaped = std::max(max_step_shaped, (xs - prev_s).norm());
      max_step_classical = std::max(max_step_classical, (xc - prev_c).norm());
    }
    prev_s = xs;
    prev_c = xc;
  }
  // Bound for the shaped one: |dh/dsigma| <= 1.5/(sigma_hi - sigma_lo), dsigma <= |w| dt,
  // plus the smooth rotation of v1, v2 (tiny at this dt): allow 3x.
  const double bound = 1.5 / (rank.sigma_hi - rank.sigma_lo) * w.norm() * dt * x0.norm();
  EXPECT_LT(max_step_shaped, 3 * bound);
  EXPECT_GT(max_step_classical, 20 * bound);  // a jump, independent of dt
}

TEST(ClassicalProjection, HardSwitchMatchesEquation24) {
  const int n = 6;
  Eigen::RowVectorXd Ji(n), Jj(n);
  Ji << 0.3, -0.2, 0.5, 0.1, -0.4, 0.25;
  Jj << -0.1, 0.4, 0.2, -0.3, 0.1, 0.5;
  Eigen::MatrixXd J(2, n);
  J << Ji, Jj;
  for (double scale : {0.0, 1e-4, 0.01, 1.0}) {
    Eigen::MatrixXd V(n, 2);
    ProjectorDirections dirs;
    pairProjectorTwoRow(Ji, Jj, 1.0, RankShaping{0.0, 1e-12}, V, dirs);
    classicalActivation(scale, 1e-3, dirs);
    const Eigen::MatrixXd N = projectorMatrix(V, dirs, n);
    // (24) with a truncated pseudo-inverse from Eigen's complete orthogonal decomposition.
    const Eigen::MatrixXd Jc = scale * J;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jc, Eigen::ComputeThinU | Eigen::ComputeThinV);
    Eigen::MatrixXd Sp = Eigen::MatrixXd::Zero(2, 2);
    for (int i = 0; i < 2; ++i)
      if (svd.singularValues()[i] >= 1e-3) Sp(i, i) = 1.0 / svd.singularValues()[i];
    const Eigen::MatrixXd Jp = svd.matrixV() * Sp * svd.matrixU().transpose();
    const Eigen::MatrixXd Nref = Eigen::MatrixXd::Identity(n, n) - Jc.transpose() * Jp.transpose();
    EXPECT_TRUE((N - Nref).isZero(1e-10)) << "scale " << scale;
    EXPECT_TRUE((classicalProjectorMatrix(Jc, 1e-3) - Nref).isZero(1e-10));
  }
}

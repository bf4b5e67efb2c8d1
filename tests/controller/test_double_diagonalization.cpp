// Double diagonalization (19)-(22): modal property against Eigen's generalized eigensolver,
// the closed form of the contact pair, and simulated overshoot/decay (own RK4) for
// zeta in {0.3, 0.7, 1.0} of a 1-DOF and a 2-body contact, within 2 %.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <random>

#include "controller/double_diagonalization.hpp"

using namespace tauguard::controller;

namespace {

template <int N>
SquareMatrix<N> randomSpd(std::mt19937& rng, double shift) {
  std::uniform_real_distribution<double> u(-1, 1);
  SquareMatrix<N> A;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A(i, j) = u(rng);
  return A * A.transpose() + shift * SquareMatrix<N>::Identity();
}

/// RK4 for x'' = -M^-1 (D x' + K x); returns the trajectory of r = c^T x sampled each step.
template <int N>
std::vector<double> simulate(const SquareMatrix<N>& M, const SquareMatrix<N>& D,
                             const SquareMatrix<N>& K, ColumnVector<N> x, ColumnVector<N> v,
                             const ColumnVector<N>& c, double dt, int steps) {
  const SquareMatrix<N> Mi = M.inverse();
  auto acc = [&](const ColumnVector<N>& xx, const ColumnVector<N>& vv) -> ColumnVector<N> {
    return -Mi * (D * vv + K * xx);
  };
  std::vector<double> r;
  r.reserve(static_cast<std::size_t>(steps) + 1);
  r.push_back(c.dot(x));
  for (int s = 0; s < steps; ++s) {
    const ColumnVector<N> k1x = v, k1v = acc(x, v);
    const ColumnVector<N> k2x = v + 0.5 * dt * k1v,
                          k2v = acc(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
    const ColumnVector<N> k3x = v + 0.5 * dt * k2v,
                          k3v = acc(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
    const ColumnVector<N> k4x = v + dt * k3v, k4v = acc(x + dt * k3x, v + dt * k3v);
    x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    r.push_back(c.dot(x));
  }
  return r;
}

/// Checks a response r(t) from r(0) = r0, r'(0) = 0 of a mode with eigenfrequency w and
/// damping zeta against the textbook: peak overshoot exp(-pi zeta / sqrt(1 - zeta^2)) and
/// period 2 pi / (w sqrt(1 - zeta^2)) for zeta < 1; for zeta = 1 no zero crossing and
/// r = r0 (1 + w t) e^{-w t}.
void checkResponse(const std::vector<double>& r, double dt, double w, double zeta) {
  const double r0 = r.front();
  if (zeta < 1.0) {
    // first minimum after the start
    std::size_t i = 1;
    while (i + 1 < r.size() && !(r[i] <= r[i - 1] && r[i] <= r[i + 1])) ++i;
    ASSERT_LT(i + 1, r.size());
    const double overshoot = -r[i] / r0;
    const double expected = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(overshoot / expected, 1.0, 0.02) << "zeta " << zeta;
    const double t_peak = static_cast<double>(i) * dt;
    const double t_expected = M_PI / (w * std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(t_peak / t_expected, 1.0, 0.02) << "zeta " << zeta;
  } else {
    double worst = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double t = static_cast<double>(i) * dt;
      EXPECT_GT(r[i] / r0, -1e-9) << "critically damped response crossed zero at t = " << t;
      worst = std::max(worst, std::abs(r[i] - r0 * (1 + w * t) * std::exp(-w * t)));
    }
    EXPECT_LT(worst / std::abs(r0), 0.02);
  }
}

}  // namespace

TEST(DoubleDiagonalization, ModalDampingAgainstGeneralizedEigenSolver) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const SquareMatrix<6> M = randomSpd<6>(rng, 0.3);
    SquareMatrix<6> K = randomSpd<6>(rng, 0.0);
    if (trial % 2) {  // rank-deficient PSD K
      Eigen::SelfAdjointEigenSolver<SquareMatrix<6>> es(K);
      ColumnVector<6> l = es.eigenvalues();
      l.head<2>().setZero();
      K = es.eigenvectors() * l.asDiagonal() * es.eigenvectors().transpose();
    }
    ColumnVector<6> zeta;
    zeta << 0.1, 0.3, 0.5, 0.7, 1.0, 1.3;
    SquareMatrix<6> D;
    ASSERT_TRUE(doubleDiagonalization<6>(M, K, zeta, D));
    EXPECT_TRUE(D.isApprox(D.transpose(), 1e-12));
    Eigen::GeneralizedSelfAdjointEigenSolver<SquareMatrix<6>> ges(
        K, M);  // K phi = lambda M phi, phi^T M phi = 1
    const SquareMatrix<6> Phi = ges.eigenvectors();
    const SquareMatrix<6> Dm = Phi.transpose() * D * Phi;
    for (int i = 0; i < 6; ++i) {
      const double lam = std::max(ges.eigenvalues()[i], 0.0);
      // sqrt amplifies round-off of zero eigenvalues (1e-16 -> 1e-8): absolute slack 1e-7
      EXPECT_NEAR(Dm(i, i), 2 * zeta[i] * std::sqrt(lam), 1e-8 * (1 + std::sqrt(lam)) + 1e-7)
          << trial << "," << i;
      for (int j = 0; j < 6; ++j)
        if (j != i) {
          EXPECT_NEAR(Dm(i, j), 0.0, 1e-8 * (1 + D.norm()) + 1e-7);
        }
    }
  }
  SquareMatrix<2> Mbad;
  Mbad << 1, 2, 2, 1;
  SquareMatrix<2> D2;
  EXPECT_FALSE(doubleDiagonalization<2>(Mbad, SquareMatrix<2>::Identity(), 0.7, D2));
}

TEST(DoubleDiagonalization, ContactPairClosedForm) {
  for (auto [mi, mj, k, z] : {std::tuple{1.5, 4.0, 600.0, 0.5}, std::tuple{0.2, 30.0, 10.0, 1.0}}) {
    SquareMatrix<2> M = Eigen::Vector2d(mi, mj).asDiagonal(), K, D, Dref;
    K << k, -k, -k, k;
    ASSERT_TRUE(doubleDiagonalization<2>(M, K, z, D));
    const double mu = mi * mj / (mi + mj);
    Dref << 1, -1, -1, 1;
    Dref *= 2 * z * std::sqrt(k * mu);
    EXPECT_TRUE(D.isApprox(Dref, 1e-10)) << D << "\nvs\n" << Dref;
  }
}

TEST(DoubleDiagonalization, OneDofSimulationShowsCommandedDamping) {
  const double m = 2.3, k = 150.0, w = std::sqrt(k / m), dt = 1e-4;
  for (double zeta : {0.3, 0.7, 1.0}) {
    SquareMatrix<1> M, K, D;
    M << m;
    K << k;
    ASSERT_TRUE(doubleDiagonalization<1>(M, K, zeta, D));
    EXPECT_NEAR(D(0, 0), scalarDamping(m, k, zeta), 1e-12);
    const auto r = simulate<1>(M, D, K, ColumnVector<1>(0.02), ColumnVector<1>(0.0),
                               ColumnVector<1>(1.0), dt, static_cast<int>(8.0 / w / dt));
    checkResponse(r, dt, w, zeta);
  }
}

TEST(DoubleDiagonalization, TwoBodyContactSimulationShowsCommandedDamping) {
  // (19)-(21): M_d = diag(M_d,i, M_d,j), K_d = k [1 -1; -1 1]. The distance r = d_j - d_i
  // is the stiff mode, with reduced mass mu and eigenfrequency sqrt(k/mu).
  const double mi = 1.5, mj = 4.0,
               k = 2 * 30.0 * (0.10 - 0.04) / 0.01;  // local stiffness at d = 4 cm
  const double mu = mi * mj / (mi + mj), w = std::sqrt(k / mu), dt = 1e-5;
  for (double zeta : {0.3, 0.7, 1.0}) {
    SquareMatrix<2> M = Eigen::Vector2d(mi, mj).asDiagonal(), K, D;
    K << k, -k, -k, k;
    ASSERT_TRUE(doubleDiagonalization<2>(M, K, zeta, D));
    ColumnVector<2> x(-0.004, 0.006);  // arbitrary split of a 1 cm compression between the points
    const auto r = simulate<2>(M, D, K, x, ColumnVector<2>::Zero(), ColumnVector<2>(-1.0, 1.0), dt,
                               static_cast<int>(8.0 / w / dt));
    checkResponse(r, dt, w, zeta);
  }
}

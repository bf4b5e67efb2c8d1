// Transition shaping (37), (38), Table II, Table III and (39).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>

#include "controller/transition_shaping.hpp"

using namespace tauguard::controller;

namespace {
double fdSlope(const TransitionShaping& s, double z, double h = 1e-7) {
  return (nullSpaceGain(s, z + h) - nullSpaceGain(s, z - h)) / (2 * h);
}
}  // namespace

TEST(TransitionShaping, TableIIConditionsHold) {
  for (auto [z1, z2] : {std::pair{0.05, 0.13}, std::pair{0.02, 0.18}, std::pair{0.2, 0.275}}) {
    const TransitionShaping s{TransitionShape::Cubic, z1, z2};
    EXPECT_NEAR(nullSpaceGain(s, z1), 0.0, 1e-15);
    EXPECT_NEAR(nullSpaceGain(s, z2), 1.0, 1e-15);
    // one-sided slopes at the ends vanish (C^1 joints with the constant pieces)
    const double h = 1e-7;
    EXPECT_NEAR((nullSpaceGain(s, z1 + h) - nullSpaceGain(s, z1)) / h, 0.0, 1e-4);
    EXPECT_NEAR((nullSpaceGain(s, z2) - nullSpaceGain(s, z2 - h)) / h, 0.0, 1e-4);
    // slope at the middle is N'_max and it is the maximum slope over the interval
    const double mid = 0.5 * (z1 + z2);
    EXPECT_NEAR(fdSlope(s, mid), maxSlope(s), 1e-5 * maxSlope(s));
    double best = 0.0;
    for (double z = z1 - 0.05; z < z2 + 0.05; z += 1e-5) best = std::max(best, fdSlope(s, z, 1e-8));
    EXPECT_NEAR(best, maxSlope(s), 1e-3 * maxSlope(s));
    // monotone, in [0, 1]
    double prev = -1.0;
    for (double z = z1 - 0.1; z < z2 + 0.1; z += 1e-4) {
      const double N = nullSpaceGain(s, z);
      EXPECT_GE(N, prev);
      EXPECT_GE(N, 0.0);
      EXPECT_LE(N, 1.0);
      EXPECT_NEAR(activation(s, z), 1.0 - N, 1e-15);
      prev = N;
    }
  }
}

TEST(TransitionShaping, CubicMatchesIndependentSolutionOfTableII) {
  // Solve the four end conditions of Table II for k1..k4 as a linear system, then the
  // fifth condition g'(mid) = N'_max determines the width: N'_max = 1.5/(z2 - z1).
  const double z1 = 0.05, z2 = 0.13;
  Eigen::Matrix4d A;
  Eigen::Vector4d b(0, 1, 0, 0);
  A << z1 * z1 * z1, z1 * z1, z1, 1,  //
      z2 * z2 * z2, z2 * z2, z2, 1,   //
      3 * z1 * z1, 2 * z1, 1, 0,      //
      3 * z2 * z2, 2 * z2, 1, 0;
  const Eigen::Vector4d k = A.fullPivLu().solve(b);
  const auto kc = cubicCoefficients(z1, z2);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(kc[static_cast<std::size_t>(i)], k[i], 1e-9 * std::max(1.0, std::abs(k[i])));
  const TransitionShaping s{TransitionShape::Cubic, z1, z2};
  for (double z = z1; z <= z2; z += 0.001) {
    const double g = ((k[0] * z + k[1]) * z + k[2]) * z + k[3];
    EXPECT_NEAR(nullSpaceGain(s, z), g, 1e-9);
  }
  const double mid = 0.5 * (z1 + z2);
  const double gp = 3 * k[0] * mid * mid + 2 * k[1] * mid + k[2];
  EXPECT_NEAR(gp, 1.5 / (z2 - z1), 1e-8);
}

TEST(TransitionShaping, TableIIINumbers) {
  const TransitionShaping e2{TransitionShape::Cubic, 0.05, 0.13},
      e3{TransitionShape::Cubic, 0.02, 0.18};
  EXPECT_DOUBLE_EQ(std::round(maxSlope(e2) * 10) / 10, 18.8);  // 18.75, printed as 18.8
  EXPECT_DOUBLE_EQ(std::round(maxSlope(e3) * 10) / 10, 9.4);   // 9.375, printed as 9.4
  EXPECT_NEAR(shapingFromMaxSlope(TransitionShape::Cubic, 0.05, 18.75).z2, 0.13, 1e-12);
  EXPECT_NEAR(shapingFromMaxSlope(TransitionShape::Cubic, 0.02, 9.375).z2, 0.18, 1e-12);
  // From the printed (rounded) N'_max the interval is recovered within the rounding.
  EXPECT_NEAR(shapingFromMaxSlope(TransitionShape::Cubic, 0.05, 18.8).z2, 0.13, 3e-4);
  EXPECT_NEAR(shapingFromMaxSlope(TransitionShape::Cubic, 0.02, 9.4).z2, 0.18, 1e-3);
}

TEST(TransitionShaping, AffineAlternativeHasTwoThirdsTheInterval) {
  const double Np = 18.75;
  const auto c = shapingFromMaxSlope(TransitionShape::Cubic, 0.05, Np);
  const auto a = shapingFromMaxSlope(TransitionShape::Affine, 0.05, Np);
  EXPECT_NEAR((a.z2 - a.z1) / (c.z2 - c.z1), 2.0 / 3.0, 1e-12);
  for (double z = a.z1 + 1e-4; z < a.z2 - 1e-4; z += 1e-3)
    EXPECT_NEAR(fdSlope(a, z), Np, 1e-5 * Np);
  EXPECT_NEAR(nullSpaceGain(a, 0.5 * (a.z1 + a.z2)), 0.5, 1e-12);
}

TEST(TransitionShaping, MaxSlopeFromTorqueRateLimit) {
  // (39): N' = taudot_max / |zdot tau_sec|  = 60 / (0.25 * 20) = 12 1/m
  EXPECT_NEAR(maxSlopeFromTorqueRate(60.0, 0.25, 20.0), 12.0, 1e-12);
  EXPECT_NEAR(maxSlopeFromTorqueRate(60.0, -0.25, 20.0), 12.0, 1e-12);
  const auto s =
      shapingFromMaxSlope(TransitionShape::Cubic, 0.05, maxSlopeFromTorqueRate(60.0, 0.25, 20.0));
  EXPECT_NEAR(s.z2, 0.05 + 0.125, 1e-12);
  // Moving through the transition at zdot with tau_sec: the projected torque rate is bounded
  // by taudot_max (the purpose of (39)).
  const double zdot = 0.25, tau_sec = 20.0, dt = 1e-4;
  double worst = 0.0;
  for (double z = s.z1 - 0.01; z < s.z2 + 0.01; z += zdot * dt) {
    const double r = std::abs(nullSpaceGain(s, z + zdot * dt) - nullSpaceGain(s, z)) * tau_sec / dt;
    worst = std::max(worst, r);
  }
  EXPECT_LE(worst, 60.0 * (1 + 1e-6));
  EXPECT_GE(worst, 60.0 * 0.99);
}

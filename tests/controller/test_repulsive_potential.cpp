// Potential (7), force (8), stiffness: F(0) = F_max, V is C^2 and F is C^1 at d0 (and at the
// penetration continuation d = 0), by finite differences against the closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/repulsive_potential.hpp"

using namespace tauguard::controller;

namespace {
const RepulsiveParams kP{30.0, 0.10};  // Table III
double Vf(double d) {
  return repulsivePotential(kP, d);
}
double Ff(double d) {
  return repulsiveForce(kP, d);
}
}  // namespace

TEST(RepulsivePotential, ForceAtContactIsFmaxAndZeroOutside) {
  EXPECT_DOUBLE_EQ(repulsiveForce(kP, 0.0), 30.0);
  EXPECT_DOUBLE_EQ(repulsiveStiffness(kP, 0.0), 2.0 * 30.0 / 0.10);
  EXPECT_DOUBLE_EQ(repulsivePotential(kP, 0.0), 30.0 * 0.10 / 3.0);
  for (double d : {0.1, 0.1000001, 0.2, 5.0}) {
    EXPECT_EQ(Vf(d), 0.0);
    EXPECT_EQ(Ff(d), 0.0);
    EXPECT_EQ(repulsiveStiffness(kP, d), 0.0);
  }
  // A value inside, against (8) written out by hand: 30/0.01 * (0.04 - 0.1)^2 = 10.8 N.
  EXPECT_NEAR(Ff(0.04), 10.8, 1e-12);
}

TEST(RepulsivePotential, ForceIsMinusGradientAndStiffnessIsMinusForceSlope) {
  const double h = 1e-6;
  for (double d = -0.05; d <= 0.2; d += 0.0037) {
    const double dV = (Vf(d + h) - Vf(d - h)) / (2 * h);
    const double dF = (Ff(d + h) - Ff(d - h)) / (2 * h);
    EXPECT_NEAR(-dV, Ff(d), 1e-6) << "d = " << d;
    EXPECT_NEAR(-dF, repulsiveStiffness(kP, d), 1e-4) << "d = " << d;
  }
}

TEST(RepulsivePotential, VIsC2AndFIsC1AtD0) {
  const double d0 = kP.d0;
  for (double h : {1e-3, 1e-4, 1e-5}) {
    // one-sided first and second differences of V from the left and the right
    const double V1l = (Vf(d0) - Vf(d0 - h)) / h, V1r = (Vf(d0 + h) - Vf(d0)) / h;
    const double V2l = (Vf(d0) - 2 * Vf(d0 - h) + Vf(d0 - 2 * h)) / (h * h);
    const double V2r = (Vf(d0 + 2 * h) - 2 * Vf(d0 + h) + Vf(d0)) / (h * h);
    const double F1l = (Ff(d0) - Ff(d0 - h)) / h, F1r = (Ff(d0 + h) - Ff(d0)) / h;
    // Left/right limits agree to O(h): the slope of V'' is 2 F_max/d0^2 = 6000.
    EXPECT_NEAR(V1l, V1r, 1e4 * h * h + 1e-9);
    EXPECT_NEAR(V2l, V2r, 2 * 6000 * 2 * h + 1e-6);
    EXPECT_NEAR(F1l, F1r, 6000 * h + 1e-6);
  }
  // The third derivative jumps (V is not C^3): -V''' = 2 F_max/d0^2 on the left, 0 right.
  const double h = 1e-4;
  const double k_l = repulsiveStiffness(kP, d0 - h);
  EXPECT_NEAR(k_l / h, 2 * kP.F_max / (d0 * d0), 1e-6);
}

TEST(RepulsivePotential, PenetrationContinuationIsC2AndRepels) {
  const double h = 1e-5;
  const double F1l = (Ff(0.0) - Ff(-h)) / h, F1r = (Ff(h) - Ff(0.0)) / h;
  EXPECT_NEAR(F1l, F1r, 6000 * h + 1e-6);
  EXPECT_DOUBLE_EQ(repulsiveStiffness(kP, -0.01), repulsiveStiffness(kP, 0.0));
  EXPECT_GT(Ff(-0.01), kP.F_max);
  EXPECT_NEAR(Ff(-0.01), 30.0 + 600.0 * 0.01, 1e-12);
}

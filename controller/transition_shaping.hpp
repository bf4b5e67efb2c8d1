#pragma once
/// \file
/// Transition shaping of a unilateral constraint's null-space projector, paper Sec. III-D.
///
///   (37) N_des(z) = 0 for z < z1,  g(z) for z1 <= z <= z2,  1 for z > z2
///   (38) g(z) = k1 z^3 + k2 z^2 + k3 z + k4
///   Table II: g(z1) = 0, g(z2) = 1, g'(z1) = g'(z2) = 0, g'((z1 + z2)/2) = N'_max
///   (34) a_des = 1 - N_des(z)            (activation: 1 = fully locked, 0 = free)
///   (39) N'_max = taudot_sec,proj,max * | dz/dt * tau_sec |^-1
///
/// Solving Table II (4 coefficients + the interval width as unknowns): with
/// s = (z - z1)/(z2 - z1), g = 3 s^2 - 2 s^3, whose slope at the middle is
/// 1.5 / (z2 - z1); hence z2 = z1 + 1.5 / N'_max.  Table III: (0.05, 0.13) -> 18.75 ~ 18.8,
/// (0.02, 0.18) -> 9.375 ~ 9.4 [1/m].
/// The affine alternative (the paper's remark after Fig. 8) has the constant slope
/// 1/(z2 - z1): for the same N'_max the interval is 2/3 of the cubic one, z2 = z1 + 1/N'_max,
/// but N_des is only C^0 at z1 and z2.

#include <array>

namespace tauguard::controller {

enum class TransitionShape { Cubic, Affine };

struct TransitionShaping {
  TransitionShape shape = TransitionShape::Cubic;
  double z1 = 0.05;  ///< full activation (locking) at and below z1
  double z2 = 0.13;  ///< free above z2; z2 > z1
};

/// (37): the desired scalar null-space gain N_des(z) in [0, 1].
double nullSpaceGain(const TransitionShaping& s, double z);
/// dN_des/dz.
double nullSpaceGainSlope(const TransitionShaping& s, double z);
/// (34): a_des(z) = 1 - N_des(z).
inline double activation(const TransitionShaping& s, double z) {
  return 1.0 - nullSpaceGain(s, z);
}
/// N'_max = max dN_des/dz: 1.5/(z2-z1) (cubic) or 1/(z2-z1) (affine).
double maxSlope(const TransitionShaping& s);
/// Interval width z2 - z1 that gives the slope \p N_prime_max [1/unit of z].
double intervalWidth(TransitionShape shape, double N_prime_max);
/// The shaping with z2 determined by N'_max (Table II solved for z2).
TransitionShaping shapingFromMaxSlope(TransitionShape shape, double z1, double N_prime_max);
/// (39): N'_max = taudot_max / |zdot_max * tau_sec_max| from a torque-rate limit [Nm/s],
/// a worst-case rate of the activation variable [unit/s] and a worst-case lower-level
/// torque along the constraint direction [Nm].
double maxSlopeFromTorqueRate(double taudot_max, double zdot_max, double tau_sec_max);
/// Coefficients {k1, k2, k3, k4} of (38) in the variable z itself (for checks and docs).
std::array<double, 4> cubicCoefficients(double z1, double z2);

}  // namespace tauguard::controller

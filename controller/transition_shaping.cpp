#include "controller/transition_shaping.hpp"

#include <cmath>

namespace tauguard::controller {

double nullSpaceGain(const TransitionShaping& s, double z) {
  if (z < s.z1) return 0.0;  // Eq. (37), fully locked
  if (z > s.z2) return 1.0;  // Eq. (37), free
  const double t = (z - s.z1) / (s.z2 - s.z1);
  if (s.shape == TransitionShape::Affine) return t;
  return t * t * (3.0 - 2.0 * t);  // Eq. (38) with the conditions of Table II
}

double nullSpaceGainSlope(const TransitionShaping& s, double z) {
  if (z < s.z1 || z > s.z2) return 0.0;
  const double w = s.z2 - s.z1;
  if (s.shape == TransitionShape::Affine) return 1.0 / w;
  const double t = (z - s.z1) / w;
  return 6.0 * t * (1.0 - t) / w;
}

double maxSlope(const TransitionShaping& s) {
  const double w = s.z2 - s.z1;
  return (s.shape == TransitionShape::Affine ? 1.0 : 1.5) / w;
}

double intervalWidth(TransitionShape shape, double N_prime_max) {
  return (shape == TransitionShape::Affine ? 1.0 : 1.5) / N_prime_max;
}

TransitionShaping shapingFromMaxSlope(TransitionShape shape, double z1, double N_prime_max) {
  return {shape, z1, z1 + intervalWidth(shape, N_prime_max)};
}

double maxSlopeFromTorqueRate(double taudot_max, double zdot_max, double tau_sec_max) {
  return taudot_max / std::abs(zdot_max * tau_sec_max);  // Eq. (39)
}

std::array<double, 4> cubicCoefficients(double z1, double z2) {
  // g(z) = 3 t^2 - 2 t^3, t = (z - z1)/w  expanded in z.
  const double w = z2 - z1;
  const double a = -2.0 / (w * w * w), b = 3.0 / (w * w);
  // a (z - z1)^3 + b (z - z1)^2
  const double k1 = a;
  const double k2 = -3.0 * a * z1 + b;
  const double k3 = 3.0 * a * z1 * z1 - 2.0 * b * z1;
  const double k4 = -a * z1 * z1 * z1 + b * z1 * z1;
  return {k1, k2, k3, k4};
}

}  // namespace tauguard::controller

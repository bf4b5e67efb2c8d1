#include "controller/repulsive_potential.hpp"

namespace tauguard::controller {

RepulsiveEval evaluateRepulsive(const RepulsiveParams& p, double d) {
  RepulsiveEval r;
  if (d > p.d0) return r;  // outside the field: unilateral, no torque
  const double inv_d0_2 = 1.0 / (p.d0 * p.d0);
  if (d >= 0.0) {
    const double s = d - p.d0;                    // <= 0
    r.V = -p.F_max * inv_d0_2 * s * s * s / 3.0;  // Eq. (7)
    r.F = p.F_max * inv_d0_2 * s * s;             // Eq. (8)
    r.k = -2.0 * p.F_max * inv_d0_2 * s;          // d^2V/dd^2, used in Eq. (21)
    return r;
  }
  // Penetration: linear continuation with the contact stiffness (see header).
  const double k0 = 2.0 * p.F_max / p.d0;
  r.V = p.F_max * p.d0 / 3.0 - p.F_max * d + 0.5 * k0 * d * d;
  r.F = p.F_max - k0 * d;
  r.k = k0;
  return r;
}

double repulsivePotential(const RepulsiveParams& p, double d) {
  return evaluateRepulsive(p, d).V;
}
double repulsiveForce(const RepulsiveParams& p, double d) {
  return evaluateRepulsive(p, d).F;
}
double repulsiveStiffness(const RepulsiveParams& p, double d) {
  return evaluateRepulsive(p, d).k;
}

}  // namespace tauguard::controller

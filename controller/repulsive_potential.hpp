#pragma once
/// \file
/// Repulsive potential field of one contact-point pair, paper Sec. II-A.
///
///   (7)  V(d) = -F_max / (3 d0^2) (d - d0)^3   for d <= d0,   0 for d > d0
///   (8)  F(d) = -dV/dd = F_max / d0^2 (d - d0)^2   for d <= d0, 0 for d > d0
///        k(d) = d^2 V / dd^2 = -dF/dd = 2 F_max (d0 - d) / d0^2   (local stiffness, (21))
///
/// V is C^2 and F is C^1 at d = d0; F(0) = F_max, k(0) = 2 F_max / d0.
///
/// Deviation from the paper (which assumes d >= 0): for a penetration d < 0 (overlapping
/// volumes, signed distance from the collision server) the force is continued *linearly*
/// with the contact stiffness k0 = k(0) = 2 F_max / d0:
///   F(d) = F_max + k0 (-d),  k(d) = k0,  V(d) = V(0) - F_max d + k0 d^2 / 2   for d < 0,
/// so V stays C^2 and F C^1 across d = 0, the force keeps repelling, and the stiffness
/// (hence the damping (22) and the stability margin at the sample time) stays bounded.

namespace tauguard::controller {

struct RepulsiveParams {
  double F_max = 30.0;  ///< maximum force F(0) [N], > 0
  double d0 = 0.10;     ///< distance at which the field starts [m], > 0
};

/// Value of the potential, the repulsive force and the local stiffness at one distance.
struct RepulsiveEval {
  double V = 0.0;  ///< potential (7) [J]
  double F = 0.0;  ///< repulsive force (8) [N], >= 0
  double k = 0.0;  ///< local stiffness d^2V/dd^2 [N/m], >= 0
};

/// \brief Evaluates (7), (8) and the local stiffness at the signed distance \p d [m].
RepulsiveEval evaluateRepulsive(const RepulsiveParams& p, double d);

/// (7) alone. \return V(d)
double repulsivePotential(const RepulsiveParams& p, double d);
/// (8) alone. \return F(d)
double repulsiveForce(const RepulsiveParams& p, double d);
/// Local stiffness k = d^2V/dd^2. \return k(d)
double repulsiveStiffness(const RepulsiveParams& p, double d);

}  // namespace tauguard::controller

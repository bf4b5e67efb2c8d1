#pragma once
/// \file
/// The classical, hard-switching null-space projection, paper Sec. III-A (comparison only).
///
///   (24) N = I - J^T J^{+T}
///   (25) J = U S V^T,   (26) J^+ = V S^+ U^T
///   (29) N = I - V A V^T,  (30) A = diag(a_1..a_m, 0),  (31) a_i = 0 if sigma_i < eps, else 1
///
/// For a unilateral contact constraint the task Jacobian exists only where the field acts.
/// Our choice (the paper leaves it open): the constraint Jacobian of pair (i, j) is
///   J_c = (F_rep(d) / F_max) [J_i; J_j],
/// the repulsive task's own torque direction scaled by its magnitude (like the 3-DOF example
/// of Sec. III-G, whose primary Jacobian derives from tau_prim). Its singular values grow
/// from 0 at d = d0; when one crosses eps the direction is switched on in one sample: the
/// torque jump of the paper's Fig. 12.

#include <Eigen/Core>

#include "controller/null_space_projector.hpp"

namespace tauguard::controller {

/// \brief Hard-switch activations (31) for the pair directions already in \p dirs
/// (computed by pairProjectorTwoRow / pairProjectorRelative with a_des = 1):
/// a_k = 1 if scale * sigma_k >= eps else 0.
void classicalActivation(double scale, double eps, ProjectorDirections& dirs);

/// \brief Reference (24)/(29)-(31) as an explicit n x n matrix from a full SVD of J (m x n).
/// Not real-time (allocates); for tests and offline comparison.
Eigen::MatrixXd classicalProjectorMatrix(const Eigen::MatrixXd& J, double eps);

}  // namespace tauguard::controller

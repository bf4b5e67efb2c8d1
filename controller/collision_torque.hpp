#pragma once
/// \file
/// Self-collision avoidance torque of one contact-point pair, paper Sec. II.
///
///   (6)  dV/dq = -F_rep(d) [J_i  J_j],  J_i = e^T J_x,i restricted to the joints after the
///        branch-off point of the two chains (a shared joint moves both points rigidly)
///   (16) d_i' = J_i q',  d_j' = J_j q'  (positive from x_i to x_j), so d' = d_j' - d_i'
///   (11) M_d = diag(M_d,i, M_d,j),  M_d,i^-1 = J_i M^-1 J_i^T  (18)
///   (21) K_d = k(d) [1 -1; -1 1],  k = d^2V/dd^2
///   (22) D_d = D(M_d, K_d, zeta)   (double diagonalization; for this rank-one K_d exactly
///        D_d = 2 zeta sqrt(k mu) [1 -1; -1 1], mu = (M_d,i^-1 + M_d,j^-1)^-1, used in closed form)
///   (23) tau_coll += [J_i; J_j]^T ( [-F; F] - D_d [d_i'; d_j'] )
///
/// Immobile points (inverse reflected mass <= kImmobileInverseMass, e.g. the base, or the
/// ancestor link of a pair on one chain): the mass is infinite; (22) reduces to the limit
/// D_d = 2 zeta sqrt(k m) [1 -1; -1 1] with m the mobile point's mass (exact limit of the
/// 2 x 2 double diagonalization as the other mass -> infinity); both immobile: D_d = 0.
///
/// One-row relative form (the paper's remark after (22)): J_rel = J_j - J_i,
///   M_rel^-1 = J_rel M^-1 J_rel^T,  D_rel = 2 zeta sqrt(k M_rel),
///   tau_coll += J_rel^T (F - D_rel d').

#include <Eigen/Core>

#include "controller/repulsive_potential.hpp"
#include "services/contact/contact_pair.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::controller {

/// \brief Rows J_i, J_j (1 x n each, overwritten) of pair \p p from the point Jacobians,
/// joints strictly below model.branchOff(body_a, body_b) only. Requires forwardKinematics.
void pairJacobians(const model::Model& model, const model::Data& data, const ContactPair& p,
                   Eigen::Ref<Eigen::RowVectorXd> J_i, Eigen::Ref<Eigen::RowVectorXd> J_j);

/// Joints a pair's rows can be nonzero on: the chains of body_a and body_b strictly below
/// their branch-off point (disjoint), as filled by pairJacobians().
struct PairSupport {
  int* idx = nullptr;  ///< capacity nv: J_i's joints [0, n_i), then J_j's [n_i, n_i + n_j)
  int n_i = 0, n_j = 0;
  int size() const { return n_i + n_j; }
};

/// \brief Same as above, and the joints of each row into \p support (its idx has room for nv).
void pairJacobians(const model::Model& model, const model::Data& data, const ContactPair& p,
                   Eigen::Ref<Eigen::RowVectorXd> J_i, Eigen::Ref<Eigen::RowVectorXd> J_j,
                   PairSupport& support);

/// \brief (11), (21), (22): 2 x 2 damping of a pair from the inverse reflected masses.
void pairDamping(double minv_i, double minv_j, double k, double zeta, Eigen::Matrix2d& D);

/// \brief Scalar damping of the relative form from the inverse relative mass.
double relativeDamping(double minv_rel, double k, double zeta);

}  // namespace tauguard::controller

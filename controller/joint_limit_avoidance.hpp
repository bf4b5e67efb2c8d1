#pragma once
/// \file
/// Upper priority level a: joint-limit avoidance as unilateral constraints, one per limit,
/// with the same field (7), (8), damping (18), (22) and transition shaping (37), (38) as a
/// contact pair, the "distance" being z = q_k - q_lower or q_upper - q_k [rad or m].
///
///   tau_a,k = F(q_k - lo_k) - F(hi_k - q_k) - D_k q'_k,
///   D_k = 2 zeta sqrt(k m_k),  m_k = 1 / (M^-1)_kk   (reflected inertia along e_k, (18))
///   a_k = max(a_des(q_k - lo_k), a_des(hi_k - q_k)),   N_a = diag(1 - a_k)
/// The joint directions are orthonormal, so N_a is diagonal and (46) holds exactly.
/// Continuous joints have no limits and are skipped.

#include <Eigen/Core>

#include "controller/repulsive_potential.hpp"
#include "controller/transition_shaping.hpp"
#include "services/model/model.hpp"

namespace tauguard::controller {

struct JointLimitParams {
  bool enabled = true;
  RepulsiveParams field{10.0, 0.15};  ///< F_max [Nm], d0 [rad]
  double zeta = 0.7;
  TransitionShaping shaping{TransitionShape::Cubic, 0.05, 0.20};  ///< z in [rad] from the limit
};

/// \brief tau_a (overwritten) and activations a (size n) of the joint-limit level.
void jointLimitAvoidance(const model::Model& model, const Eigen::MatrixXd& Minv,
                         const JointLimitParams& p, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                         Eigen::Ref<Eigen::VectorXd> tau_a, Eigen::Ref<Eigen::VectorXd> a);

/// x <- N_a x = diag(1 - a) x.
inline void applyJointLimitProjector(const Eigen::Ref<const Eigen::VectorXd>& a,
                                     Eigen::Ref<Eigen::VectorXd> x) {
  x.array() *= (1.0 - a.array());
}

}  // namespace tauguard::controller

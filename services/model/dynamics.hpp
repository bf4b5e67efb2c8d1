#pragma once
/// \file
/// Joint-space dynamics  M(q) qdd + c(q, qd) + g(q) = tau.

#include "model.hpp"

namespace tauguard::model {

/// \brief Joint-space inertia M(q) by the composite-rigid-body algorithm [Featherstone 2008,
/// ch. 6], in world coordinates; also fills the gravity torques data.g from the composite
/// masses at no extra cost. Requires forwardKinematics(q) first.
///   (1) composite inertia of subtree k: Ic_k = I_k + sum over children c of Ic_c
///   (2) M(j, k) = S_j^T Ic_k S_k for j = k or an ancestor of k
///   (3) g_k = S_k^T Ic_k a_0, a_0 = [-gravity; 0]
/// \return data.M, nv x nv, full symmetric
const MatrixX& crba(const Model& model, Data& data);

/// \brief Gravity torques g(q) alone (composite masses), requires forwardKinematics(q).
/// \return data.g
const VectorX& computeGravity(const Model& model, Data& data);

/// \brief Inverse dynamics by the recursive Newton-Euler algorithm in world coordinates:
/// tau = M qdd + c + (with_gravity ? g : 0). Requires forwardKinematics(q).
/// \return data.tau
const VectorX& rnea(const Model& model, Data& data, const Eigen::Ref<const VectorX>& qd,
                    const Eigen::Ref<const VectorX>& qdd, bool with_gravity = true);

/// \brief Coriolis and centrifugal torques c(q, qd) = rnea(q, qd, 0) without gravity.
/// Requires forwardKinematics(q). \return data.c
const VectorX& coriolis(const Model& model, Data& data, const Eigen::Ref<const VectorX>& qd);

/// \brief The model update of one control cycle: forwardKinematics, crba (M and g) and
/// coriolis (c). \return data.M
const MatrixX& computeAll(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                          const Eigen::Ref<const VectorX>& qd);

}  // namespace tauguard::model

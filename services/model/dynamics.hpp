#pragma once
/// \file
/// Joint-space dynamics  M(q) qdd + c(q, qd) + g(q) = tau.
///
/// Every function checks its arguments in every build type (model.hpp, Data): the Data was
/// made for this Model, the vectors have nv entries, and the overloads without q run after a
/// forwardKinematics on this Data (they compute for data.q); otherwise std::invalid_argument.
/// The overloads with q run forwardKinematics(q) themselves.

#include "model.hpp"

namespace tauguard::model {

/// \brief Joint-space inertia M(q) by the composite-rigid-body algorithm [Featherstone 2008,
/// ch. 6], in the world frame; also fills the gravity torques data.g from the composite
/// masses at no extra cost. Computes for data.q, the q of the last forwardKinematics.
///   (1) composite inertia of subtree k: Ic_k = I_k + sum over children c of Ic_c
///   (2) M(j, k) = S_j^T Ic_k S_k for j = k or an ancestor of k
///   (3) g_k = S_k^T Ic_k a_0, a_0 = [-gravity; 0]
/// \return data.M, nv x nv, full symmetric
/// \throws std::invalid_argument if the Data is of another Model or holds no kinematics
const MatrixX& crba(const Model& model, Data& data);

/// Same, at \p q (size nv): forwardKinematics(q), then crba.
const MatrixX& crba(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q);

/// \brief Gravity torques g(q) alone (composite masses), for data.q (after forwardKinematics).
/// \return data.g
const VectorX& computeGravity(const Model& model, Data& data);

/// Same, at \p q (size nv).
const VectorX& computeGravity(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q);

/// \brief Inverse dynamics by the recursive Newton-Euler algorithm in the world frame:
/// tau = M qdd + c + (with_gravity ? g : 0), for data.q (after forwardKinematics).
/// \param qd, qdd  size nv
/// \return data.tau
const VectorX& rnea(const Model& model, Data& data, const Eigen::Ref<const VectorX>& qd,
                    const Eigen::Ref<const VectorX>& qdd, bool with_gravity = true);

/// Same, at \p q (size nv).
const VectorX& rnea(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                    const Eigen::Ref<const VectorX>& qd, const Eigen::Ref<const VectorX>& qdd,
                    bool with_gravity = true);

/// \brief Coriolis and centrifugal torques c(q, qd) = rnea(q, qd, 0) without gravity, for
/// data.q (after forwardKinematics). \return data.c
const VectorX& coriolis(const Model& model, Data& data, const Eigen::Ref<const VectorX>& qd);

/// Same, at \p q (size nv).
const VectorX& coriolis(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                        const Eigen::Ref<const VectorX>& qd);

/// \brief M^-1 of data.M (after crba) by the factorization along the tree, M = L^T L
/// [Featherstone 2008, §6.5, the "LTL" factorization]. With parent[k] < k the factor has M's
/// own sparsity (L(k, i) is non-zero only for i = k or an ancestor of k: no fill-in), and so
/// has Y = L^-1. M^-1 = Y Y^T is then the sum over k of the outer products of column k of Y,
/// which is non-zero only on k's subtree: rows and columns k .. Data::subtree_end[k] - 1,
/// contiguous in the depth-first joint order (model.hpp). Cost: the sum of depth^2 over the
/// joints plus the sum of subtree size^2, against n^3 for a dense Cholesky and inverse (a
/// branched robot's arms, heads and fingers share only their common ancestors).
/// Reads data.M's entries of ancestor pairs only (crba leaves the others zero); works in
/// data.L. \p Minv (nv x nv) is full and exactly symmetric.
/// \return false, \p Minv unspecified, if M is not positive definite (a pivot not > 0, NaN
/// included)
/// \throws std::invalid_argument if the Data is of another Model or \p Minv is not nv x nv
bool inverseInertia(const Model& model, Data& data, MatrixX& Minv);

/// \brief The model update of one control cycle: forwardKinematics, crba (M and g) and
/// coriolis (c). \return data.M
const MatrixX& computeAll(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                          const Eigen::Ref<const VectorX>& qd);

}  // namespace tauguard::model

#pragma once
/// \file
/// Transition-shaped null-space projector of one contact-point pair, paper Sec. III-B, IV.
///
///   (42) N_ij = I - V_ij A_ij,des V_ij^T
///   (43) A_ij,des = diag(a_des(d_ij), a_des(d_ij), 0, ..., 0)
///   (44) [J_i; J_j] V_ij = [x x 0]: the first two right singular vectors span the rows.
///   (46) v_k^T N = (1 - a_k) v_k^T for the constraint directions, v_k^T for the rest.
///
/// Only the (at most two) constraint directions v_1, v_2 are computed, from the 2 x 2 Gram
/// matrix [J_i; J_j][J_i; J_j]^T = U S^2 U^T:  v_k = [J_i; J_j]^T u_k / sigma_k (v_2 is
/// re-orthogonalised against v_1). N is never formed: it is applied to vectors,
/// x <- x - sum_k a_k v_k (v_k^T x), O(n).
///
/// One-row relative form (the paper's remark after (22)): the single direction
/// v = J_rel^T / |J_rel|, J_rel = J_j - J_i = d(d_ij)/dq, N = I - a v v^T.
///
/// Rank deficiency (deviation/extension, the paper is silent): when a singular value sigma_k
/// goes to zero (J_i parallel to J_j, or a point immobile, or a point on a joint axis) the
/// direction v_k is undefined and may jump. A hard rank threshold would bring back the jump
/// the shaping removes. Each direction's activation is therefore shaped by its own singular
/// value with the same cubic: a_k = a_des(d) * h(sigma_k), h = 0 below sigma_lo, 1 above
/// sigma_hi, smoothstep in between. a_k v_k v_k^T is then continuous through the rank change,
/// and for sigma_k >= sigma_hi (the regular case) (43) holds exactly.

#include <Eigen/Core>

#include <span>

namespace tauguard::controller {

/// Shaping of a direction's activation by its singular value [m/rad].
struct RankShaping {
  double sigma_lo = 1e-3;
  double sigma_hi = 1e-2;
};

/// h(sigma): 0 below sigma_lo, 1 above sigma_hi, C^1 cubic between.
double rankWeight(const RankShaping& r, double sigma);

/// Constraint directions of one projector (at most 2), filled by the functions below.
struct ProjectorDirections {
  int count = 0;                 ///< number of directions with sigma > 0
  double sigma[2] = {0.0, 0.0};  ///< singular values, descending
  double a[2] = {0.0, 0.0};      ///< effective activations a_k = a_des * h(sigma_k)
};

/// \brief Two-row form (42)-(44): right singular vectors of [J_i; J_j] into the columns of
/// \p V (n x 2), effective activations from \p a_des and the rank shaping.
void pairProjectorTwoRow(const Eigen::Ref<const Eigen::RowVectorXd>& J_i,
                         const Eigen::Ref<const Eigen::RowVectorXd>& J_j, double a_des,
                         const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V,
                         ProjectorDirections& dirs);

/// \brief Same, when J_i and J_j are known to vanish off \p support (the pair's joints below
/// the branch-off point): O(|support|) instead of O(n); V is zero off the support.
void pairProjectorTwoRow(const Eigen::Ref<const Eigen::RowVectorXd>& J_i,
                         const Eigen::Ref<const Eigen::RowVectorXd>& J_j, double a_des,
                         const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V,
                         ProjectorDirections& dirs, std::span<const int> support);

/// \brief One-row relative form: v = J_rel^T/|J_rel| into column 0 of \p V.
void pairProjectorRelative(const Eigen::Ref<const Eigen::RowVectorXd>& J_rel, double a_des,
                           const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V,
                           ProjectorDirections& dirs);

/// \brief x <- N x = x - sum_k a_k v_k (v_k^T x)  (N symmetric, so also x^T N).
void applyProjector(const Eigen::Ref<const Eigen::MatrixXd>& V, const ProjectorDirections& dirs,
                    Eigen::Ref<Eigen::VectorXd> x);

/// \brief Same, for directions that vanish off \p support (from the sparse pairProjectorTwoRow).
void applyProjector(const Eigen::Ref<const Eigen::MatrixXd>& V, const ProjectorDirections& dirs,
                    Eigen::Ref<Eigen::VectorXd> x, std::span<const int> support);

}  // namespace tauguard::controller

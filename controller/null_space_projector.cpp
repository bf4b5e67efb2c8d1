#include "controller/null_space_projector.hpp"

#include <algorithm>
#include <cmath>

namespace tauguard::controller {

double rankWeight(const RankShaping& r, double sigma) {
  if (sigma <= r.sigma_lo) return 0.0;
  if (sigma >= r.sigma_hi) return 1.0;
  const double t = (sigma - r.sigma_lo) / (r.sigma_hi - r.sigma_lo);
  return t * t * (3.0 - 2.0 * t);
}

void pairProjectorTwoRow(const Eigen::Ref<const Eigen::RowVectorXd>& J_i,
                         const Eigen::Ref<const Eigen::RowVectorXd>& J_j, double a_des,
                         const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V, ProjectorDirections& dirs) {
  dirs = ProjectorDirections{};
  // Gram matrix G = [J_i; J_j][J_i; J_j]^T = U S^2 U^T (reduced SVD, footnote 7).
  Eigen::Matrix2d G;
  G(0, 0) = J_i.squaredNorm();
  G(1, 1) = J_j.squaredNorm();
  G(0, 1) = G(1, 0) = J_i.dot(J_j);
  if (G(0, 0) + G(1, 1) <= 0.0) return;
  // Closed-form symmetric 2 x 2 eigen-decomposition: s2[0] >= s2[1] >= 0, u0 for s2[0].
  const double m = 0.5 * (G(0, 0) + G(1, 1)), h = 0.5 * (G(0, 0) - G(1, 1)), b = G(0, 1);
  const double r = std::sqrt(h * h + b * b);
  const double s2[2] = {m + r, std::max(m - r, 0.0)};
  double u0x, u0y;
  if (r == 0.0) {
    u0x = 1.0;
    u0y = 0.0;
  } else if (h >= 0.0) {  // (h + r, b) is the better conditioned of the two eigenvector forms
    const double nx = h + r, inv = 1.0 / std::sqrt(nx * nx + b * b);
    u0x = nx * inv;
    u0y = b * inv;
  } else {
    const double ny = r - h, inv = 1.0 / std::sqrt(b * b + ny * ny);
    u0x = b * inv;
    u0y = ny * inv;
  }
  const double u[2][2] = {{u0x, u0y}, {-u0y, u0x}};
  for (int k = 0; k < 2; ++k) {
    if (s2[k] <= 0.0) break;
    auto v = V.col(k);
    v.noalias() = u[k][0] * J_i.transpose();
    v.noalias() += u[k][1] * J_j.transpose();
    if (k == 1) v -= V.col(0).dot(v) * V.col(0);  // re-orthogonalise (Gram round-off)
    const double nv = v.norm();
    if (nv <= 0.0) break;
    v /= nv;
    dirs.sigma[k] = std::sqrt(s2[k]);
    dirs.a[k] = a_des * rankWeight(rank, dirs.sigma[k]);  // Eq. (43), rank-shaped
    dirs.count = k + 1;
  }
}

void pairProjectorRelative(const Eigen::Ref<const Eigen::RowVectorXd>& J_rel, double a_des,
                           const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V, ProjectorDirections& dirs) {
  dirs = ProjectorDirections{};
  const double s = J_rel.norm();
  if (s <= 0.0) return;
  V.col(0) = J_rel.transpose() / s;  // Eq. (41): v_1 = J_1xn^T
  dirs.sigma[0] = s;
  dirs.a[0] = a_des * rankWeight(rank, s);
  dirs.count = 1;
}

void applyProjector(const Eigen::Ref<const Eigen::MatrixXd>& V, const ProjectorDirections& dirs,
                    Eigen::Ref<Eigen::VectorXd> x) {
  // Eq. (42) applied to a vector. Directions are orthonormal, so the order does not matter.
  for (int k = 0; k < dirs.count; ++k) {
    if (dirs.a[k] == 0.0) continue;
    x -= (dirs.a[k] * V.col(k).dot(x)) * V.col(k);
  }
}

}  // namespace tauguard::controller

#include "controller/null_space_projector.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace tauguard::controller {

double rankWeight(const RankShaping& r, double sigma) {
  if (sigma <= r.sigma_lo) return 0.0;
  if (sigma >= r.sigma_hi) return 1.0;
  const double t = (sigma - r.sigma_lo) / (r.sigma_hi - r.sigma_lo);
  return t * t * (3.0 - 2.0 * t);
}

namespace {

/// Dense index set 0..n-1.
struct AllIndices {
  Eigen::Index n;
  Eigen::Index size() const { return n; }
  Eigen::Index operator[](Eigen::Index t) const { return t; }
};
/// Sparse index set (the joints the rows can be nonzero on).
struct SomeIndices {
  std::span<const int> idx;
  Eigen::Index size() const { return static_cast<Eigen::Index>(idx.size()); }
  Eigen::Index operator[](Eigen::Index t) const { return idx[static_cast<std::size_t>(t)]; }
};

template <class Indices>
void twoRowImpl(const Eigen::Ref<const Eigen::RowVectorXd>& J_i,
                const Eigen::Ref<const Eigen::RowVectorXd>& J_j, double a_des,
                const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V, ProjectorDirections& dirs,
                const Indices& I) {
  dirs = ProjectorDirections{};
  const Eigen::Index m_idx = I.size();
  // Gram matrix G = [J_i; J_j][J_i; J_j]^T = U S^2 U^T (reduced SVD, footnote 7).
  double g00 = 0.0, g11 = 0.0, g01 = 0.0;
  for (Eigen::Index t = 0; t < m_idx; ++t) {
    const double x = J_i[I[t]], y = J_j[I[t]];
    g00 += x * x;
    g11 += y * y;
    g01 += x * y;
  }
  if (g00 + g11 <= 0.0) return;
  // Closed-form symmetric 2 x 2 eigen-decomposition: s2[0] >= s2[1] >= 0, u0 for s2[0].
  const double m = 0.5 * (g00 + g11), h = 0.5 * (g00 - g11), b = g01;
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
  // V is zero off the index set: clear the two columns, then fill the set.
  V.col(0).setZero();
  V.col(1).setZero();
  double* v0 = V.col(0).data();
  for (int k = 0; k < 2; ++k) {
    if (s2[k] <= 0.0) break;
    double* v = V.col(k).data();
    for (Eigen::Index t = 0; t < m_idx; ++t) v[I[t]] = u[k][0] * J_i[I[t]] + u[k][1] * J_j[I[t]];
    if (k == 1) {  // re-orthogonalise (Gram round-off)
      double c = 0.0;
      for (Eigen::Index t = 0; t < m_idx; ++t) c += v0[I[t]] * v[I[t]];
      for (Eigen::Index t = 0; t < m_idx; ++t) v[I[t]] -= c * v0[I[t]];
    }
    double nn = 0.0;
    for (Eigen::Index t = 0; t < m_idx; ++t) nn += v[I[t]] * v[I[t]];
    const double nv = std::sqrt(nn);
    if (nv <= 0.0) break;
    const double inv_nv = 1.0 / nv;
    for (Eigen::Index t = 0; t < m_idx; ++t) v[I[t]] *= inv_nv;
    dirs.sigma[k] = std::sqrt(s2[k]);
    dirs.a[k] = a_des * rankWeight(rank, dirs.sigma[k]);  // Eq. (43), rank-shaped
    dirs.count = k + 1;
  }
}

template <class Indices>
void applyImpl(const Eigen::Ref<const Eigen::MatrixXd>& V, const ProjectorDirections& dirs,
               Eigen::Ref<Eigen::VectorXd> x, const Indices& I) {
  // Eq. (42) applied to a vector. Directions are orthonormal, so the order does not matter.
  const Eigen::Index m_idx = I.size();
  for (int k = 0; k < dirs.count; ++k) {
    if (dirs.a[k] == 0.0) continue;
    const double* v = V.col(k).data();
    double c = 0.0;
    for (Eigen::Index t = 0; t < m_idx; ++t) c += v[I[t]] * x[I[t]];
    c *= dirs.a[k];
    for (Eigen::Index t = 0; t < m_idx; ++t) x[I[t]] -= c * v[I[t]];
  }
}

}  // namespace

void pairProjectorTwoRow(const Eigen::Ref<const Eigen::RowVectorXd>& J_i,
                         const Eigen::Ref<const Eigen::RowVectorXd>& J_j, double a_des,
                         const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V,
                         ProjectorDirections& dirs) {
  twoRowImpl(J_i, J_j, a_des, rank, V, dirs, AllIndices{J_i.size()});
}

void pairProjectorTwoRow(const Eigen::Ref<const Eigen::RowVectorXd>& J_i,
                         const Eigen::Ref<const Eigen::RowVectorXd>& J_j, double a_des,
                         const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V,
                         ProjectorDirections& dirs, std::span<const int> support) {
  twoRowImpl(J_i, J_j, a_des, rank, V, dirs, SomeIndices{support});
}

void pairProjectorRelative(const Eigen::Ref<const Eigen::RowVectorXd>& J_rel, double a_des,
                           const RankShaping& rank, Eigen::Ref<Eigen::MatrixXd> V,
                           ProjectorDirections& dirs) {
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
  applyImpl(V, dirs, x, AllIndices{x.size()});
}

void applyProjector(const Eigen::Ref<const Eigen::MatrixXd>& V, const ProjectorDirections& dirs,
                    Eigen::Ref<Eigen::VectorXd> x, std::span<const int> support) {
  applyImpl(V, dirs, x, SomeIndices{support});
}

}  // namespace tauguard::controller

#include "controller/reflected_mass.hpp"

namespace tauguard::controller {

namespace {
/// Dot product with four independent partial sums (a single running sum is latency-bound).
inline double dot(const double* a, const double* b, Eigen::Index n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  Eigen::Index k = 0;
  for (; k + 4 <= n; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  for (; k < n; ++k) s0 += a[k] * b[k];
  return (s0 + s2) + (s1 + s3);
}
}  // namespace

bool computeInverseInertia(const Eigen::MatrixXd& M, Eigen::LLT<Eigen::MatrixXd>& llt,
                           Eigen::MatrixXd& Minv) {
  // Eigen's LLT lets NaN through (NaN <= 0 is false): a non-finite M is not positive definite.
  if (!M.allFinite()) return false;
  llt.compute(M);
  if (llt.info() != Eigen::Success) return false;
  // M^-1 = L^-T L^-1 from M = L L^T, without the general triangular solve against I (whose
  // blocked kernels dominate at n ~ 20): (a) X = L^-1 into the lower triangle of Minv, column
  // by column (column-oriented forward substitution, e_j is zero above j: n^3/6 flops);
  // (b) Minv(i, j) = sum_{k >= i} X(k, i) X(k, j), i >= j, in place (column j of the result
  // only overwrites entries of X no later entry needs: ascending columns, ascending rows);
  // (c) mirror to the upper triangle, so Minv is exactly symmetric.
  const Eigen::Index n = M.rows();
  const Eigen::MatrixXd& L = llt.matrixLLT();  // lower triangle holds L
  double* X = Minv.data();
  const double* Ld = L.data();
  // Multiply by 1/L(k, k) instead of n^2/2 serial divisions (on the stack up to kStack joints).
  constexpr Eigen::Index kStack = 128;
  double inv_buf[kStack];
  const bool buffered = n <= kStack;
  if (buffered)
    for (Eigen::Index k = 0; k < n; ++k) inv_buf[k] = 1.0 / Ld[k * n + k];
  auto inv_diag = [&](Eigen::Index k) { return buffered ? inv_buf[k] : 1.0 / Ld[k * n + k]; };
  for (Eigen::Index j = 0; j < n; ++j) {
    double* __restrict x = X + j * n;
    for (Eigen::Index i = j; i < n; ++i) x[i] = 0.0;
    x[j] = 1.0;
    for (Eigen::Index k = j; k < n; ++k) {
      const double* __restrict lk = Ld + k * n;
      const double xk = x[k] * inv_diag(k);
      x[k] = xk;
      for (Eigen::Index i = k + 1; i < n; ++i) x[i] -= xk * lk[i];
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    double* xj = X + j * n;
    for (Eigen::Index i = j; i < n; ++i) xj[i] = dot(X + i * n + i, xj + i, n - i);
  }
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i) X[i * n + j] = X[j * n + i];
  return true;
}

double inverseReflectedMass(const Eigen::MatrixXd& Minv,
                            const Eigen::Ref<const Eigen::RowVectorXd>& J,
                            Eigen::Ref<Eigen::VectorXd> w) {
  // Eq. (18). J_i is nonzero only on the joints after the branch-off point: use the sparsity
  // (a chain of ~7 joints instead of n^2) when the row is short enough to index on the stack.
  constexpr int kMaxSparse = 32;
  int idx[kMaxSparse];
  int nz = 0;
  for (Eigen::Index k = 0; k < J.size(); ++k) {
    if (J[k] == 0.0) continue;
    if (nz == kMaxSparse) {
      w.noalias() = Minv * J.transpose();
      return J.dot(w.transpose());
    }
    idx[nz++] = static_cast<int>(k);
  }
  double s = 0.0;
  for (int a = 0; a < nz; ++a) {
    double row = 0.0;
    for (int b = 0; b < nz; ++b) row += Minv(idx[a], idx[b]) * J[idx[b]];
    s += J[idx[a]] * row;
  }
  return s;
}

double inverseReflectedMass(const Eigen::MatrixXd& Minv,
                            const Eigen::Ref<const Eigen::RowVectorXd>& J, const int* idx,
                            int count) {
  double s = 0.0;
  for (int a = 0; a < count; ++a) {
    const double* col =
        Minv.data() + static_cast<Eigen::Index>(idx[a]) * Minv.rows();  // M^-1 symmetric
    double row = 0.0;
    for (int b = 0; b < count; ++b) row += col[idx[b]] * J[idx[b]];
    s += J[idx[a]] * row;
  }
  return s;
}

}  // namespace tauguard::controller

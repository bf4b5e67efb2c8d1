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

#include "controller/reflected_mass.hpp"

namespace tauguard::controller {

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

#include "controller/classical_projection.hpp"

#include <Eigen/SVD>

namespace tauguard::controller {

void classicalActivation(double scale, double eps, ProjectorDirections& dirs) {
  for (int k = 0; k < dirs.count; ++k)
    dirs.a[k] = (scale * dirs.sigma[k] < eps) ? 0.0 : 1.0;  // Eq. (31)
}

Eigen::MatrixXd classicalProjectorMatrix(const Eigen::MatrixXd& J, double eps) {
  const Eigen::Index n = J.cols();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);  // Eq. (25)
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i) {
    if (svd.singularValues()[i] < eps) continue;                   // Eq. (31)
    N -= svd.matrixV().col(i) * svd.matrixV().col(i).transpose();  // Eq. (29)
  }
  return N;
}

}  // namespace tauguard::controller

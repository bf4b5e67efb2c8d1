#include "controller/cartesian_impedance.hpp"

#include <cmath>

#include "controller/double_diagonalization.hpp"

namespace tauguard::controller {

CartesianImpedanceData::CartesianImpedanceData(int nv) : J(6, nv), MinvJt(nv, 6), tmp_n(nv) {
  J.setZero();
  MinvJt.setZero();
  Lambda_inv.setZero();
  Lambda.setZero();
  K.setZero();
  D.setZero();
  error.setZero();
  xdot.setZero();
  wrench.setZero();
  tmp6.setZero();
  tmp_n.setZero();
}

bool cartesianImpedance(const model::Model& model, const model::Data& mdata,
                        const Eigen::MatrixXd& Minv, int link, const CartesianImpedanceParams& p,
                        const CartesianTarget& target, const Eigen::Ref<const Eigen::VectorXd>& qd,
                        CartesianImpedanceData& d, Eigen::Ref<Eigen::VectorXd> tau) {
  model::linkJacobian(model, mdata, link, d.J);
  const model::SE3 X = model::linkPlacement(model, mdata, link);
  // Pose error, world frame.
  d.error.head<3>() = target.p - X.p;
  const Eigen::Quaterniond q_cur(X.R), q_des(target.R);
  Eigen::Quaterniond q_err = q_des * q_cur.conjugate();
  if (q_err.w() < 0.0) q_err.coeffs() = -q_err.coeffs();
  d.error.tail<3>() = 2.0 * q_err.vec();
  d.xdot.noalias() = d.J * qd;
  // Lambda = (J M^-1 J^T)^-1, regularised.
  d.MinvJt.noalias() = Minv * d.J.transpose();
  d.Lambda_inv.noalias() = d.J * d.MinvJt;
  d.Lambda_inv.diagonal().array() += p.lambda_reg * d.Lambda_inv.trace() / 6.0 + 1e-12;
  d.K.setZero();
  d.K.diagonal().head<3>().setConstant(p.K_t);
  d.K.diagonal().tail<3>().setConstant(p.K_r);
  // Eigen's LLT does not flag NaN (NaN <= 0 is false): finiteness is checked explicitly.
  bool ok = d.Lambda_inv.allFinite();
  if (ok) {
    d.llt.compute(d.Lambda_inv);
    ok = d.llt.info() == Eigen::Success;
  }
  if (ok) {
    d.Lambda.setIdentity();
    d.llt.solveInPlace(d.Lambda);
    ok = d.Lambda.allFinite() &&
         doubleDiagonalization<6>(d.Lambda, d.K, p.zeta, d.D) &&  // Eq. (22) reused
         d.D.allFinite();
  }
  if (!ok) {
    d.D.setZero();
    d.wrench.setZero();
    tau.setZero();
    return false;
  }
  d.tmp6 = target.twist - d.xdot;
  d.wrench.noalias() = d.K * d.error;
  d.wrench.noalias() += d.D * d.tmp6;
  tau.noalias() = d.J.transpose() * d.wrench;
  if (!tau.allFinite()) {  // a non-finite target or velocity: no torque rather than NaN
    d.D.setZero();
    d.wrench.setZero();
    tau.setZero();
    return false;
  }
  return true;
}

void projectImpedanceNullSpace(const Eigen::MatrixXd& /*Minv*/, CartesianImpedanceData& d,
                               Eigen::Ref<Eigen::VectorXd> x) {
  // x - J^T Lambda J M^-1 x = x - J^T Lambda (M^-1 J^T)^T x
  d.tmp6.noalias() = d.MinvJt.transpose() * x;
  d.wrench.noalias() = d.Lambda * d.tmp6;
  x.noalias() -= d.J.transpose() * d.wrench;
}

void postureTorque(const PostureParams& p, const Eigen::MatrixXd& M,
                   const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& q_d,
                   const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> tau) {
  for (Eigen::Index k = 0; k < q.size(); ++k)
    tau[k] = p.stiffness * (q_d[k] - q[k]) - scalarDamping(M(k, k), p.stiffness, p.zeta) * qd[k];
}

}  // namespace tauguard::controller

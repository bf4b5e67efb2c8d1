#include "controller/joint_limit_avoidance.hpp"

#include <algorithm>

#include "controller/double_diagonalization.hpp"

namespace tauguard::controller {

void jointLimitAvoidance(const model::Model& model, const Eigen::MatrixXd& Minv,
                         const JointLimitParams& p, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                         Eigen::Ref<Eigen::VectorXd> tau_a, Eigen::Ref<Eigen::VectorXd> a) {
  tau_a.setZero();
  a.setZero();
  if (!p.enabled) return;
  for (int k = 0; k < model.nv; ++k) {
    const auto& jt = model.joints[static_cast<std::size_t>(k)];
    if (jt.continuous || !(jt.upper > jt.lower)) continue;
    const double z_lo = q[k] - jt.lower, z_hi = jt.upper - q[k];
    const RepulsiveEval lo = evaluateRepulsive(p.field, z_lo);  // Eqs. (7), (8)
    const RepulsiveEval hi = evaluateRepulsive(p.field, z_hi);
    const double kk = lo.k + hi.k;
    const double m = Minv(k, k) > 0.0 ? 1.0 / Minv(k, k) : 0.0;     // Eq. (18) with J = e_k^T
    tau_a[k] = lo.F - hi.F - scalarDamping(m, kk, p.zeta) * qd[k];  // Eqs. (22), (23)
    a[k] = std::max(activation(p.shaping, z_lo), activation(p.shaping, z_hi));  // Eq. (34)
  }
}

}  // namespace tauguard::controller

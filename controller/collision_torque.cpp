#include "controller/collision_torque.hpp"

#include <cmath>

#include "controller/double_diagonalization.hpp"
#include "controller/reflected_mass.hpp"

namespace tauguard::controller {

void pairJacobians(const model::Model& model, const model::Data& data, const ContactPair& p,
                   Eigen::Ref<Eigen::RowVectorXd> J_i, Eigen::Ref<Eigen::RowVectorXd> J_j) {
  J_i.setZero();
  J_j.setZero();
  // Joints after the branch-off point only (remark under Eq. (5)).
  const int first = (p.body_a >= 0 && p.body_b >= 0) ? model.branchOff(p.body_a, p.body_b) : -1;
  if (p.body_a >= 0)
    model::addDirectionalJacobian(model, data, p.body_a, p.point_a, p.normal, 1.0, J_i,
                                  first);  // Eq. (16)
  if (p.body_b >= 0)
    model::addDirectionalJacobian(model, data, p.body_b, p.point_b, p.normal, 1.0, J_j, first);
}

void pairJacobians(const model::Model& model, const model::Data& data, const ContactPair& p,
                   Eigen::Ref<Eigen::RowVectorXd> J_i, Eigen::Ref<Eigen::RowVectorXd> J_j,
                   PairSupport& support) {
  pairJacobians(model, data, p, J_i, J_j);
  // The same chains addDirectionalJacobian walks.
  const int first = (p.body_a >= 0 && p.body_b >= 0) ? model.branchOff(p.body_a, p.body_b) : -1;
  int n = 0;
  if (p.body_a >= 0)
    for (int k = p.body_a; k >= 0 && k != first; k = model.parent[static_cast<std::size_t>(k)])
      support.idx[n++] = k;
  support.n_i = n;
  if (p.body_b >= 0)
    for (int k = p.body_b; k >= 0 && k != first; k = model.parent[static_cast<std::size_t>(k)])
      support.idx[n++] = k;
  support.n_j = n - support.n_i;
}

void pairDamping(double minv_i, double minv_j, double k, double zeta, Eigen::Matrix2d& D) {
  D.setZero();
  if (k <= 0.0) return;
  const bool imm_i = minv_i <= kImmobileInverseMass, imm_j = minv_j <= kImmobileInverseMass;
  if (imm_i && imm_j) return;
  if (imm_i || imm_j) {
    // Limit of (22) for an infinite reflected mass: only the mobile point is damped.
    const double m = 1.0 / (imm_i ? minv_j : minv_i);
    D << 1.0, -1.0, -1.0, 1.0;
    D *= scalarDamping(m, k, zeta);
    return;
  }
  // Eq. (22) for M_d = diag(m_i, m_j) (11) and the rank-one K_d (21): the stiff mode is the
  // relative motion with reduced mass mu, the other mode has zero stiffness (no damping), so
  // the double diagonalization is exactly D = 2 zeta sqrt(k mu) [1 -1; -1 1]
  // (checked against doubleDiagonalization<2> in test_collision_torque /
  // test_double_diagonalization).
  const double mu = 1.0 / (minv_i + minv_j);
  D << 1.0, -1.0, -1.0, 1.0;
  D *= scalarDamping(mu, k, zeta);
}

double relativeDamping(double minv_rel, double k, double zeta) {
  if (k <= 0.0 || minv_rel <= kImmobileInverseMass) return 0.0;
  return scalarDamping(1.0 / minv_rel, k, zeta);
}

}  // namespace tauguard::controller

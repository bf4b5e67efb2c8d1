#pragma once
/// \file
/// Joint-space inverse inertia and reflected (operational-space) masses, paper Sec. II-B-1.
///
///   (16) d_i' = J_i q',   J_i = e_i^T J_x,i   (1 x n)
///   (18) M_d,i^-1 = J_i M^-1 J_i^T
///
/// M^-1 is computed once per control cycle (model::inverseInertia: the factorization along the
/// kinematic tree, M = L^T L) and shared by every contact pair, the Cartesian impedance and the
/// joint-limit level.
///
/// Immobile points: a point whose row J_i vanishes (it lies on the base, or on the common
/// ancestor of the pair so no joint "after the branch-off point" moves it) has an infinite
/// reflected mass. We never form M_d,i = 1/(J_i M^-1 J_i^T): the inverse mass is returned
/// and callers test it against kImmobileInverseMass.

#include <Eigen/Core>

namespace tauguard::controller {

/// Inverse reflected masses at or below this value [1/kg] are treated as immobile (infinite mass).
inline constexpr double kImmobileInverseMass = 1e-12;

/// \brief (18): J M^-1 J^T for one row J (1 x n), exploiting the zeros of J (joints not
/// after the branch-off point). \p w (size n) is scratch for long dense rows.
double inverseReflectedMass(const Eigen::MatrixXd& Minv,
                            const Eigen::Ref<const Eigen::RowVectorXd>& J,
                            Eigen::Ref<Eigen::VectorXd> w);

/// \brief (18) when the joints J can be nonzero on are known: J M^-1 J^T over \p idx[0..count)
/// only (the chain below the branch-off point, collision_torque.hpp), O(count^2).
double inverseReflectedMass(const Eigen::MatrixXd& Minv,
                            const Eigen::Ref<const Eigen::RowVectorXd>& J, const int* idx,
                            int count);

}  // namespace tauguard::controller

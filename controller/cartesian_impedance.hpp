#pragma once
/// \file
/// Lower priority level b: 6-DOF Cartesian impedance at a TCP frame, then an optional joint
/// posture task in the impedance's dynamically consistent null space.
///
///   x' = J q'  (J: 6 x n, [linear; angular], world, at the TCP origin)
///   Lambda = (J M^-1 J^T)^-1                       (operational-space inertia, [Khatib 1987])
///   K = diag(K_t I3, K_r I3),  D = D(Lambda, K, zeta)   (double diagonalization, Eq. (22))
///   e = [p_d - p;  2 sgn(w) vec(q_d q^-1)]           (world; quaternion orientation error)
///   F = K e + D (x'_d - x'),   tau_imp = J^T F
///   posture: tau_p = K_p (q_d - q) - D_p q',  D_p,kk = 2 zeta_p sqrt(K_p M_kk)
///   tau_b = tau_imp + (I - J^T Lambda J M^-1) tau_p      (applied to the vector)
///
/// Near kinematic singularities Lambda^-1 loses rank; it is regularised by adding
/// lambda_reg * trace(Lambda^-1)/6 * I before inversion (the damping only; the stiffness
/// term does not depend on Lambda).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

#include "services/model/kinematics.hpp"

namespace tauguard::controller {

struct CartesianImpedanceParams {
  bool enabled = true;
  std::string link = "right_tcp";  ///< TCP link name (resolved once at set-up)
  double K_t = 500.0;              ///< translational stiffness [N/m]
  double K_r = 100.0;              ///< rotational stiffness [Nm/rad]
  double zeta = 0.7;               ///< damping ratio of the six modes
  double lambda_reg = 1e-6;        ///< relative regularisation of J M^-1 J^T
};

struct PostureParams {
  bool enabled = false;
  double stiffness = 10.0;  ///< [Nm/rad]
  double zeta = 0.7;
};

/// Desired TCP pose and twist, world frame.
struct CartesianTarget {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();  ///< [v; w]
};

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/// Workspace of the impedance, sized once for n joints.
struct CartesianImpedanceData {
  explicit CartesianImpedanceData(int nv);
  model::Matrix6X J;                                ///< 6 x n TCP Jacobian
  Eigen::Matrix<double, Eigen::Dynamic, 6> MinvJt;  ///< n x 6, M^-1 J^T
  Matrix6 Lambda_inv, Lambda, K, D;
  Eigen::LLT<Matrix6> llt;
  Vector6 error, xdot, wrench, tmp6;
  Eigen::VectorXd tmp_n;  ///< n
};

/// \brief tau_imp = J^T (K e + D (x'_d - x')) into \p tau (overwritten). Requires
/// forwardKinematics and \p Minv of the same cycle.
/// \return false, with \p tau = 0 and D = 0, if the damping cannot be designed: the regularised
/// Lambda^-1 = J M^-1 J^T or Lambda is not positive definite or not finite, or the double
/// diagonalization (22) fails, or the torque is not finite (a non-finite target or q'). Then
/// the null space (projectImpedanceNullSpace) is undefined.
bool cartesianImpedance(const model::Model& model, const model::Data& mdata,
                        const Eigen::MatrixXd& Minv, int link, const CartesianImpedanceParams& p,
                        const CartesianTarget& target, const Eigen::Ref<const Eigen::VectorXd>& qd,
                        CartesianImpedanceData& data, Eigen::Ref<Eigen::VectorXd> tau);

/// \brief x <- (I - J^T Lambda J M^-1) x, using the last cartesianImpedance() call's J, Lambda.
void projectImpedanceNullSpace(const Eigen::MatrixXd& Minv, CartesianImpedanceData& data,
                               Eigen::Ref<Eigen::VectorXd> x);

/// \brief Posture torque tau_p = K_p (q_d - q) - D_p q' into \p tau (overwritten).
void postureTorque(const PostureParams& p, const Eigen::MatrixXd& M,
                   const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& q_d,
                   const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> tau);

}  // namespace tauguard::controller

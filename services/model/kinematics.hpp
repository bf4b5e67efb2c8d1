#pragma once
/// \file
/// Forward kinematics, frame and point Jacobians.
///
/// forwardKinematics(q) fills data.oMi and data.S and records q in data.q; every other
/// function here reads them and checks, in every build type, that the Data was made for
/// this Model and has been through forwardKinematics, that output sizes are 6 x nv, 3 x nv
/// or 1 x nv and that link and body indices exist (std::invalid_argument otherwise).

#include "model.hpp"

namespace tauguard::model {

/// \brief Forward kinematics: pose of every body frame in the world frame, data.oMi, and the
/// joint motion axes in the world frame, data.S (column k: [p_k x w_k; w_k] for a revolute
/// joint of axis w_k through p_k, [w_k; 0] for a prismatic one; w_k, p_k world frame).
/// \param q  configuration, size model.nv (recorded in data.q)
/// \return   data.oMi
/// \throws std::invalid_argument if the Data is of another Model or q has the wrong size
const std::vector<SE3>& forwardKinematics(const Model& model, Data& data,
                                          const Eigen::Ref<const VectorX>& q);

/// World pose of a link, oX_link (after forwardKinematics).
SE3 linkPlacement(const Model& model, const Data& data, int link);

/// World position of a point given in a link frame (after forwardKinematics).
Vector3 pointPosition(const Model& model, const Data& data, int link, const Vector3& p_link);

/// \brief 6 x nv Jacobian of a link frame: [linear velocity of the frame origin; angular
/// velocity], both world frame. Columns of joints that do not move the link are 0.
/// \param J output, 6 x nv (must be sized; it is overwritten)
void linkJacobian(const Model& model, const Data& data, int link, Eigen::Ref<Matrix6X> J);

/// \brief 3 x nv Jacobian of a point fixed to body \p body, the point given in the world
/// frame: xdot_world = J qdot. Columns of joints not supporting the body are 0.
/// With \p first_body >= 0 only joints strictly below \p first_body on the chain are used
/// (the joints after the branch-off point, paper Eq. (5)); pass -1 for the whole chain.
void pointJacobianWorld(const Model& model, const Data& data, int body, const Vector3& p_world,
                        Eigen::Ref<Matrix3X> J, int first_body = -1);

/// Same, for a point given in a link frame.
void pointJacobian(const Model& model, const Data& data, int link, const Vector3& p_link,
                   Eigen::Ref<Matrix3X> J);

/// \brief Row vector e^T J_x (1 x nv) of a point on \p body at \p p_world along the direction
/// \p e (world frame), restricted to joints strictly below \p first_body (-1: whole chain).
/// Accumulates: J_row += sign * e^T J_x. Cost O(depth), no allocation.
void addDirectionalJacobian(const Model& model, const Data& data, int body, const Vector3& p_world,
                            const Vector3& e, double sign, Eigen::Ref<Eigen::RowVectorXd> J_row,
                            int first_body = -1);

}  // namespace tauguard::model

#include "kinematics.hpp"

#include "data_checks.hpp"

namespace tauguard::model {

using detail::checkIndex;
using detail::checkKinematics;
using detail::checkModel;
using detail::checkShape;
using detail::checkSize;

const std::vector<SE3>& forwardKinematics(const Model& model, Data& data,
                                          const Eigen::Ref<const VectorX>& q) {
  checkModel("forwardKinematics", model, data);
  checkSize("forwardKinematics", "q", q, model.nv);
  for (int k = 0; k < model.nv; ++k) {
    const int p = model.parent[k];
    const SE3& X_parent_joint = model.X_parent_joint[k];
    SE3& oMk = data.oMi[k];
    if (p < 0) {
      oMk = X_parent_joint;
    } else {
      const SE3& oMp = data.oMi[p];
      oMk.R.noalias() = oMp.R * X_parent_joint.R;
      oMk.p.noalias() = oMp.R * X_parent_joint.p;
      oMk.p += oMp.p;
    }
    const Vector3 axis_world = oMk.R * model.axis[k];  // invariant under the joint's own motion
    if (model.joints[k].type == JointType::Revolute) {
      const Matrix3 R_q = Eigen::AngleAxisd(q[k], model.axis[k]).toRotationMatrix();
      oMk.R = oMk.R * R_q;
      data.S.col(k).head<3>() = oMk.p.cross(axis_world);
      data.S.col(k).tail<3>() = axis_world;
    } else {
      oMk.p += axis_world * q[k];
      data.S.col(k).head<3>() = axis_world;
      data.S.col(k).tail<3>().setZero();
    }
  }
  data.q = q;
  data.kinematics_valid = true;
  return data.oMi;
}

SE3 linkPlacement(const Model& model, const Data& data, int link) {
  checkKinematics("linkPlacement", model, data);
  checkIndex("linkPlacement", "link", link, 0, static_cast<long>(model.links.size()));
  const Link& L = model.links[link];
  return L.body < 0 ? L.X_body_link : data.oMi[L.body] * L.X_body_link;
}

Vector3 pointPosition(const Model& model, const Data& data, int link, const Vector3& p_link) {
  return linkPlacement(model, data, link).act(p_link);
}

void linkJacobian(const Model& model, const Data& data, int link, Eigen::Ref<Matrix6X> J) {
  checkKinematics("linkJacobian", model, data);
  checkIndex("linkJacobian", "link", link, 0, static_cast<long>(model.links.size()));
  checkShape("linkJacobian", "J", J, 6, model.nv);
  J.setZero();
  const Vector3 p_world = linkPlacement(model, data, link).p;
  for (int k = model.links[link].body; k >= 0; k = model.parent[k]) {
    J.col(k).head<3>() = data.S.col(k).head<3>() + data.S.col(k).tail<3>().cross(p_world);
    J.col(k).tail<3>() = data.S.col(k).tail<3>();
  }
}

void pointJacobianWorld(const Model& model, const Data& data, int body, const Vector3& p_world,
                        Eigen::Ref<Matrix3X> J, int first_body) {
  checkKinematics("pointJacobianWorld", model, data);
  checkShape("pointJacobianWorld", "J", J, 3, model.nv);
  checkIndex("pointJacobianWorld", "body", body, -1, model.nv);
  checkIndex("pointJacobianWorld", "first_body", first_body, -1, model.nv);
  J.setZero();
  for (int k = body; k >= 0 && k != first_body; k = model.parent[k])
    J.col(k) = data.S.col(k).head<3>() + data.S.col(k).tail<3>().cross(p_world);
}

void pointJacobian(const Model& model, const Data& data, int link, const Vector3& p_link,
                   Eigen::Ref<Matrix3X> J) {
  checkKinematics("pointJacobian", model, data);
  checkIndex("pointJacobian", "link", link, 0, static_cast<long>(model.links.size()));
  pointJacobianWorld(model, data, model.links[link].body, pointPosition(model, data, link, p_link),
                     J);
}

void addDirectionalJacobian(const Model& model, const Data& data, int body, const Vector3& p_world,
                            const Vector3& e, double sign, Eigen::Ref<Eigen::RowVectorXd> J_row,
                            int first_body) {
  checkKinematics("addDirectionalJacobian", model, data);
  checkSize("addDirectionalJacobian", "J_row", J_row, model.nv);
  checkIndex("addDirectionalJacobian", "body", body, -1, model.nv);
  checkIndex("addDirectionalJacobian", "first_body", first_body, -1, model.nv);
  // e^T (v_O + w x p) = e.v_O + w.(p x e), all world frame
  const Vector3 se = sign * e;
  const Vector3 pxe = p_world.cross(se);
  for (int k = body; k >= 0 && k != first_body; k = model.parent[k])
    J_row[k] += se.dot(data.S.col(k).head<3>()) + pxe.dot(data.S.col(k).tail<3>());
}

}  // namespace tauguard::model

#include "dynamics.hpp"

#include "data_checks.hpp"
#include "kinematics.hpp"

namespace tauguard::model {
namespace {

/// Body inertia in the world frame from the body-frame one: mass, first moment h = m c and
/// the rotational inertia about the world origin O, I_O = R I_com R^T + m (|c|^2 1 - c c^T).
void bodyInertiaWorld(const Inertia& I, const SE3& oMk, double& m, Vector3& h_world, Matrix3& I_O) {
  const Vector3 com_world = oMk.act(I.com);
  m = I.mass;
  h_world = I.mass * com_world;
  I_O.noalias() = oMk.R * I.I_com * oMk.R.transpose();
  I_O +=
      I.mass * (com_world.squaredNorm() * Matrix3::Identity() - com_world * com_world.transpose());
}

/// Spatial inertia (m, h, I_O) times a motion [v_O; w] (both world frame): [m v - h x w; h x v +
/// I_O w].
inline Vector6 inertiaTimesMotion(double m, const Vector3& h, const Matrix3& I_O,
                                  const Vector6& mv) {
  Vector6 f;
  const auto v = mv.head<3>();
  const auto w = mv.tail<3>();
  f.head<3>() = m * v - h.cross(w);
  f.tail<3>() = h.cross(v) + I_O * w;
  return f;
}

/// Spatial motion cross product [v; w] x [m0; mw] = [w x m0 + v x mw; w x mw].
inline Vector6 crossMotion(const Vector6& a, const Vector6& b) {
  Vector6 r;
  r.head<3>() = a.tail<3>().cross(b.head<3>()) + a.head<3>().cross(b.tail<3>());
  r.tail<3>() = a.tail<3>().cross(b.tail<3>());
  return r;
}

/// Spatial force cross product [v; w] x* [fl; fa] = [w x fl; v x fl + w x fa].
inline Vector6 crossForce(const Vector6& a, const Vector6& f) {
  Vector6 r;
  r.head<3>() = a.tail<3>().cross(f.head<3>());
  r.tail<3>() = a.head<3>().cross(f.head<3>()) + a.tail<3>().cross(f.tail<3>());
  return r;
}

void updateBodyInertias(const Model& model, Data& data) {
  for (int k = 0; k < model.nv; ++k)
    bodyInertiaWorld(model.inertia[k], data.oMi[k], data.m_body[k], data.h_world[k],
                     data.I_world[k]);
}

}  // namespace

using detail::checkKinematics;
using detail::checkSize;

const MatrixX& crba(const Model& model, Data& data) {
  checkKinematics("crba", model, data);
  updateBodyInertias(model, data);
  for (int k = 0; k < model.nv; ++k) {
    data.m_c[k] = data.m_body[k];
    data.h_c[k] = data.h_world[k];
    data.I_c[k] = data.I_world[k];
  }
  data.M.setZero();
  const Vector3 a0 = -model.gravity;
  for (int k = model.nv - 1; k >= 0; --k) {
    // Eq. (1): all children (index > k) have already been added into Ic_k.
    const Vector6 F = inertiaTimesMotion(data.m_c[k], data.h_c[k], data.I_c[k], data.S.col(k));
    data.M(k, k) = data.S.col(k).dot(F);
    for (int j = model.parent[k]; j >= 0; j = model.parent[j]) {  // Eq. (2)
      data.M(j, k) = data.S.col(j).dot(F);
      data.M(k, j) = data.M(j, k);
    }
    // Eq. (3): the subtree's weight, [m_c a0; h_c x a0], seen through the joint axis.
    data.g[k] = data.S.col(k).head<3>().dot(data.m_c[k] * a0) +
                data.S.col(k).tail<3>().dot(data.h_c[k].cross(a0));
    const int p = model.parent[k];
    if (p >= 0) {
      data.m_c[p] += data.m_c[k];
      data.h_c[p] += data.h_c[k];
      data.I_c[p] += data.I_c[k];
    }
  }
  return data.M;
}

const VectorX& computeGravity(const Model& model, Data& data) {
  checkKinematics("computeGravity", model, data);
  for (int k = 0; k < model.nv; ++k) {
    const Inertia& I = model.inertia[k];
    data.m_c[k] = I.mass;
    data.h_c[k] = I.mass * data.oMi[k].act(I.com);
  }
  const Vector3 a0 = -model.gravity;
  for (int k = model.nv - 1; k >= 0; --k) {
    data.g[k] = data.S.col(k).head<3>().dot(data.m_c[k] * a0) +
                data.S.col(k).tail<3>().dot(data.h_c[k].cross(a0));
    const int p = model.parent[k];
    if (p >= 0) {
      data.m_c[p] += data.m_c[k];
      data.h_c[p] += data.h_c[k];
    }
  }
  return data.g;
}

namespace {
const VectorX& rneaImpl(const Model& model, Data& data, const Eigen::Ref<const VectorX>& qd,
                        const Eigen::Ref<const VectorX>* qdd, bool with_gravity, VectorX& out,
                        bool inertias_ready, const char* function) {
  checkKinematics(function, model, data);
  checkSize(function, "qd", qd, model.nv);
  if (qdd) checkSize(function, "qdd", *qdd, model.nv);
  if (!inertias_ready) updateBodyInertias(model, data);
  Vector6 a_base = Vector6::Zero();
  if (with_gravity) a_base.head<3>() = -model.gravity;
  // Forward pass: velocities and accelerations of every body, world frame, at O.
  for (int k = 0; k < model.nv; ++k) {
    const int p = model.parent[k];
    const Vector6 vJ = data.S.col(k) * qd[k];
    if (p < 0) {
      data.v[k] = vJ;
      data.a[k] = a_base;
    } else {
      data.v[k] = data.v[p] + vJ;
      data.a[k] = data.a[p];
    }
    if (qdd) data.a[k] += data.S.col(k) * (*qdd)[k];
    data.a[k] += crossMotion(data.v[k], vJ);  // S-dot qd = v x (S qd)
    const Vector6 Iv =
        inertiaTimesMotion(data.m_body[k], data.h_world[k], data.I_world[k], data.v[k]);
    data.f[k] = inertiaTimesMotion(data.m_body[k], data.h_world[k], data.I_world[k], data.a[k]) +
                crossForce(data.v[k], Iv);
  }
  // Backward pass: joint torques, forces handed to the parents.
  for (int k = model.nv - 1; k >= 0; --k) {
    out[k] = data.S.col(k).dot(data.f[k]);
    const int p = model.parent[k];
    if (p >= 0) data.f[p] += data.f[k];
  }
  return out;
}
}  // namespace

const VectorX& rnea(const Model& model, Data& data, const Eigen::Ref<const VectorX>& qd,
                    const Eigen::Ref<const VectorX>& qdd, bool with_gravity) {
  return rneaImpl(model, data, qd, &qdd, with_gravity, data.tau, false, "rnea");
}

const VectorX& coriolis(const Model& model, Data& data, const Eigen::Ref<const VectorX>& qd) {
  return rneaImpl(model, data, qd, nullptr, false, data.c, false, "coriolis");
}

const MatrixX& crba(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q) {
  forwardKinematics(model, data, q);
  return crba(model, data);
}

const VectorX& computeGravity(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q) {
  forwardKinematics(model, data, q);
  return computeGravity(model, data);
}

const VectorX& rnea(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                    const Eigen::Ref<const VectorX>& qd, const Eigen::Ref<const VectorX>& qdd,
                    bool with_gravity) {
  forwardKinematics(model, data, q);
  return rnea(model, data, qd, qdd, with_gravity);
}

const VectorX& coriolis(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                        const Eigen::Ref<const VectorX>& qd) {
  forwardKinematics(model, data, q);
  return coriolis(model, data, qd);
}

const MatrixX& computeAll(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                          const Eigen::Ref<const VectorX>& qd) {
  checkSize("computeAll", "qd", qd, model.nv);
  forwardKinematics(model, data, q);
  crba(model, data);  // also fills the world body inertias that the Coriolis pass reuses
  rneaImpl(model, data, qd, nullptr, false, data.c, true, "computeAll");
  return data.M;
}

}  // namespace tauguard::model

#include "dynamics.hpp"

#include <cmath>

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

bool inverseInertia(const Model& model, Data& data, MatrixX& Minv) {
  detail::checkModel("inverseInertia", model, data);
  detail::checkShape("inverseInertia", "Minv", Minv, model.nv, model.nv);
  const int n = model.nv;
  const int* parent = model.parent.data();
  MatrixX& L = data.L;
  // (1) M = L^T L, from the leaves up (Featherstone's Table 6.3): only ancestor pairs are read
  // and written, so the entries of other pairs in L are never used.
  L.triangularView<Eigen::Lower>() = data.M;
  for (int k = n - 1; k >= 0; --k) {
    if (!(L(k, k) > 0.0)) return false;  // also NaN, and a non-finite M gives one
    const double l_kk = std::sqrt(L(k, k));
    if (!std::isfinite(l_kk)) return false;
    L(k, k) = l_kk;
    for (int i = parent[k]; i >= 0; i = parent[i]) L(k, i) /= l_kk;
    for (int i = parent[k]; i >= 0; i = parent[i])
      for (int j = i; j >= 0; j = parent[j]) L(i, j) -= L(k, i) * L(k, j);
  }
  // (2) Y = L^-1 in place, row by row (row k needs rows of k's ancestors only, already done):
  // Y(k, k) = 1 / L(k, k), Y(k, i) = -Y(k, k) sum_{m on the path from i to parent(k)} L(k, m)
  // Y(m, i), for i from the root down, so that L(k, m) for m >= i is still unread-over.
  int* path = data.path.data();
  for (int k = 0; k < n; ++k) {
    int depth = 0;
    for (int i = parent[k]; i >= 0; i = parent[i]) path[depth++] = i;  // parent first
    const double y_kk = 1.0 / L(k, k);
    for (int a = depth - 1; a >= 0; --a) {  // i = path[a], from the root down
      const int i = path[a];
      double s = 0.0;
      for (int b = a; b >= 0; --b) s += L(k, path[b]) * L(path[b], i);  // m = path[b] >= i
      L(k, i) = -y_kk * s;
    }
    L(k, k) = y_kk;
  }
  // (3) M^-1 = Y Y^T = sum_k y_k y_k^T, y_k = column k of Y, non-zero on k's subtree only.
  // Each (i, j) and (j, i) gets the same products in the same order: exactly symmetric.
  Minv.setZero();
  for (int k = 0; k < n; ++k) {
    const int size = data.subtree_end[static_cast<std::size_t>(k)] - k;
    const auto y = L.col(k).segment(k, size);
    Minv.block(k, k, size, size).noalias() += y * y.transpose();
  }
  return true;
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

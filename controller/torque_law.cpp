#include "controller/torque_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "controller/classical_projection.hpp"
#include "controller/collision_torque.hpp"
#include "controller/reflected_mass.hpp"
#include "services/model/dynamics.hpp"

namespace tauguard::controller {

namespace {
int checkedCapacity(const Config& c) {
  // 0 would leave no slot to keep the most critical pair in (selectPairs reads order[0]).
  if (c.max_pairs < 1)
    throw std::invalid_argument("controller: max_pairs must be >= 1 (got " +
                                std::to_string(c.max_pairs) + ")");
  if (c.environment.max_pairs < 1)
    throw std::invalid_argument("controller: environment.max_pairs must be >= 1 (got " +
                                std::to_string(c.environment.max_pairs) + ")");
  if (!(c.safe_joint_damping >= 0.0) || !std::isfinite(c.safe_joint_damping))
    throw std::invalid_argument("controller: safe_joint_damping must be finite and >= 0 (got " +
                                std::to_string(c.safe_joint_damping) + ")");
  return lawCapacity(c);
}
}  // namespace

int lawCapacity(const Config& c) {
  return c.max_pairs + c.environment.max_pairs;
}

LawData::LawData(const model::Model& model, const Config& config)
    : model_data(model),
      nv(model.nv),
      Minv(model.nv, model.nv),
      J_rows(2 * checkedCapacity(config), model.nv),
      V(model.nv, 2 * lawCapacity(config)),
      pairs(static_cast<std::size_t>(lawCapacity(config))),
      order(static_cast<std::size_t>(lawCapacity(config))),
      support(static_cast<std::size_t>(lawCapacity(config)) * static_cast<std::size_t>(model.nv)),
      cartesian(model.nv),
      w(model.nv),
      tau_g(model.nv),
      tau_a(model.nv),
      a_joint(model.nv),
      tau_coll(model.nv),
      tau_imp(model.nv),
      tau_posture(model.nv),
      tau_b(model.nv),
      tau_b_proj(model.nv),
      tau_cmd(model.nv) {
  if (config.cartesian.enabled) {
    tcp_link = model.linkIndex(config.cartesian.link);
    if (tcp_link < 0)
      throw std::invalid_argument("controller: cartesian.link '" + config.cartesian.link +
                                  "' is not a link of " + model.source);
  }
  for (const auto& [a, b] : config.projected_links) {
    const int la = model.linkIndex(a), lb = model.linkIndex(b);
    if (la < 0 || lb < 0)
      throw std::invalid_argument("controller: collision.project: '" + (la < 0 ? a : b) +
                                  "' is not a link of " + model.source);
    projected.emplace_back(std::min(la, lb), std::max(la, lb));
  }
  Minv.setZero();
  J_rows.setZero();
  V.setZero();
  for (auto* v : {&w, &tau_g, &tau_a, &a_joint, &tau_coll, &tau_imp, &tau_posture, &tau_b,
                  &tau_b_proj, &tau_cmd})
    v->setZero();
  // Unused until written: NaN makes misuse visible.
  tau_cmd.setConstant(std::numeric_limits<double>::quiet_NaN());
}

double reachDistance(const Config& c) {
  return c.mode == ProjectionMode::Classical ? c.potential.d0
                                             : std::max(c.potential.d0, c.shaping.z2);
}

double reachDistance(const Config& c, PairClass cls) {
  if (cls == PairClass::Self) return reachDistance(c);
  const EnvironmentParams& e = c.environment;
  return c.mode == ProjectionMode::Classical ? e.potential.d0
                                             : std::max(e.potential.d0, e.shaping.z2);
}

namespace {

/// Position of a pair's link pair in collision.project (PriorityOrder::Project); unlisted
/// pairs after every listed one.
int projectRank(const LawData& d, const ContactPair& p) {
  const int lo = std::min(p.link_a, p.link_b), hi = std::max(p.link_a, p.link_b);
  for (std::size_t k = 0; k < d.projected.size(); ++k)
    if (d.projected[k].first == lo && d.projected[k].second == hi) return static_cast<int>(k);
  return static_cast<int>(d.projected.size());
}

/// Picks the pairs in range, at most capacity of them (the most critical if more), and puts
/// them in priority order into data.order.
/// Fixed order of environment pairs: by source, obstacle, robot volume.
bool environmentLess(const ContactPair& a, const ContactPair& b, int x, int y) {
  if (a.source_id != b.source_id) return a.source_id < b.source_id;
  if (a.obstacle_id != b.obstacle_id) return a.obstacle_id < b.obstacle_id;
  if (a.volume_a != b.volume_a) return a.volume_a < b.volume_a;
  return x < y;
}

void selectPairs(const Config& c, LawData& d, std::span<const ContactPair> pairs) {
  const double reach_self = reachDistance(c), reach_env = reachDistance(c, PairClass::Environment);
  // Each class into slots of its own (obstacles never take a self pair's law slot): self pairs
  // [0, max_pairs), environment pairs after them, at most environment.max_pairs.
  int n = 0;
  int dropped = 0;
  for (const PairClass cls : {PairClass::Self, PairClass::Environment}) {
    const int base = n;
    const int cap = cls == PairClass::Self ? c.max_pairs : c.environment.max_pairs;
    const double reach = cls == PairClass::Self ? reach_self : reach_env;
    for (int i = 0; i < static_cast<int>(pairs.size()); ++i) {
      const ContactPair& pi = pairs[static_cast<std::size_t>(i)];
      if (pi.cls != cls) continue;
      const double di = pi.distance;
      if (!(di <= reach)) continue;      // also skips NaN
      if (!(pi.weight > 0.0)) continue;  // faded out
      if (n - base < cap) {
        d.order[static_cast<std::size_t>(n++)] = i;
        continue;
      }
      // Full: replace the least critical kept pair of the class if this one is closer.
      ++dropped;
      int worst = base;
      for (int k = base + 1; k < n; ++k)
        if (pairs[static_cast<std::size_t>(d.order[static_cast<std::size_t>(k)])].distance >
            pairs[static_cast<std::size_t>(d.order[static_cast<std::size_t>(worst)])].distance)
          worst = k;
      if (di < pairs[static_cast<std::size_t>(d.order[static_cast<std::size_t>(worst)])].distance)
        d.order[static_cast<std::size_t>(worst)] = i;
    }
  }
  auto first = d.order.begin(), last = d.order.begin() + n;
  auto key_less = [&](int x, int y) {
    const ContactPair& a = pairs[static_cast<std::size_t>(x)];
    const ContactPair& b = pairs[static_cast<std::size_t>(y)];
    switch (c.priority) {
      case PriorityOrder::Distance:
        return a.distance < b.distance;
      case PriorityOrder::Identity:
        if (a.cls != b.cls) return a.cls < b.cls;  // self pairs first (torque_law.hpp)
        if (a.cls == PairClass::Environment) return environmentLess(a, b, x, y);
        if (a.link_a != b.link_a) return a.link_a < b.link_a;
        if (a.link_b != b.link_b) return a.link_b < b.link_b;
        if (a.volume_a != b.volume_a) return a.volume_a < b.volume_a;
        if (a.volume_b != b.volume_b) return a.volume_b < b.volume_b;
        return x < y;
      case PriorityOrder::Project: {
        if (a.cls != b.cls) return a.cls < b.cls;
        if (a.cls == PairClass::Environment) return environmentLess(a, b, x, y);
        const int ra = projectRank(d, a), rb = projectRank(d, b);
        if (ra != rb) return ra < rb;
        if (a.link_a != b.link_a) return a.link_a < b.link_a;
        if (a.link_b != b.link_b) return a.link_b < b.link_b;
        if (a.volume_a != b.volume_a) return a.volume_a < b.volume_a;
        if (a.volume_b != b.volume_b) return a.volume_b < b.volume_b;
        return x < y;
      }
      case PriorityOrder::Input:
        break;
    }
    return x < y;
  };
  // Insertion sort (stable, in place, no allocation; n <= max_pairs is small).
  for (auto it = first + 1; it < last; ++it) {
    const int v = *it;
    auto j = it;
    while (j > first && key_less(v, *(j - 1))) {
      *j = *(j - 1);
      --j;
    }
    *j = v;
  }
  d.n_pairs = n;
  d.pairs_dropped = dropped;
  d.overflow = dropped > 0;
}

}  // namespace

const Eigen::VectorXd& step(const model::Model& model, const Config& c, LawData& d,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd,
                            std::span<const ContactPair> pairs, const Targets& targets) {
  // Model update (once per cycle, Sec. II-B-1).
  model::computeAll(model, d.model_data, q, qd);
  return stepAfterModelUpdate(model, c, d, q, qd, pairs, targets);
}

const Eigen::VectorXd& stepAfterModelUpdate(const model::Model& model, const Config& c, LawData& d,
                                            const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& qd,
                                            std::span<const ContactPair> pairs,
                                            const Targets& targets) {
  d.faults = kLawFaultNone;
  if (c.gravity_compensation)
    d.tau_g = d.model_data.g;
  else
    d.tau_g.setZero();
  if (!model::inverseInertia(model, d.model_data, d.Minv)) {
    // No M^-1: no reflected mass, damping, joint-limit level or impedance. Safe torque
    // g - D_safe q' (torque_law.hpp); the M^-1 of an earlier cycle is not reused.
    d.faults |= kInertiaNotPositiveDefinite;
    ++d.inertia_fault_cycles;
    d.Minv.setConstant(std::numeric_limits<double>::quiet_NaN());
    d.n_pairs = 0;
    d.pairs_dropped = 0;
    d.overflow = false;
    for (auto* v :
         {&d.tau_a, &d.a_joint, &d.tau_coll, &d.tau_imp, &d.tau_posture, &d.tau_b, &d.tau_b_proj})
      v->setZero();
    d.r_sec = 0.0;
    d.tau_cmd = d.tau_g;
    d.tau_cmd.noalias() -= c.safe_joint_damping * qd;
    return d.tau_cmd;
  }

  // --- Self-collision avoidance, Eq. (23), and the pair projectors, Eqs. (42)-(44).
  selectPairs(c, d, pairs);
  d.tau_coll.setZero();
  const bool relative = c.form == PairForm::Relative;
  for (int s = 0; s < d.n_pairs; ++s) {
    const ContactPair& p = pairs[static_cast<std::size_t>(d.order[static_cast<std::size_t>(s)])];
    PairStatus& st = d.pairs[static_cast<std::size_t>(s)];
    st = PairStatus{};
    st.input_index = d.order[static_cast<std::size_t>(s)];
    st.distance = p.distance;
    const bool env = p.cls == PairClass::Environment;
    const RepulsiveParams& potential = env ? c.environment.potential : c.potential;
    const double zeta = env ? c.environment.zeta : c.zeta;
    const double w = env ? p.weight : 1.0;  // fade factor of a vanished obstacle's pairs
    st.field = evaluateRepulsive(potential, p.distance);  // Eqs. (7), (8)
    auto J_i = d.J_rows.row(2 * s);
    auto J_j = d.J_rows.row(2 * s + 1);
    // Rows (6), (16) and the joints they can be nonzero on (below the branch-off point):
    // everything per pair below is O(those joints), not O(n).
    PairSupport sup{d.support.data() +
                    static_cast<std::size_t>(s) * static_cast<std::size_t>(d.nv)};
    pairJacobians(model, d.model_data, p, J_i, J_j, sup);
    st.n_support_i = sup.n_i;
    st.n_support_j = sup.n_j;
    const int* idx_i = sup.idx;
    const int* idx_j = sup.idx + sup.n_i;
    const std::span<const int> idx(sup.idx, static_cast<std::size_t>(sup.size()));
    auto Vp = d.V.middleCols(2 * s, 2);
    if (c.mode == ProjectionMode::Shaped)
      st.a_des = w * activation(env ? c.environment.shaping : c.shaping, p.distance);  // Eq. (34)
    else
      st.a_des = 1.0;
    bool projects = env ? c.environment.project : d.projected.empty();
    for (const auto& [la, lb] : d.projected)
      projects = projects ||
                 (!env && std::min(p.link_a, p.link_b) == la && std::max(p.link_a, p.link_b) == lb);
    if (!projects) st.a_des = 0.0;  // repels, but its projector is the identity

    if (!relative) {
      for (int t = 0; t < sup.n_i; ++t) st.ddot_i += J_i[idx_i[t]] * qd[idx_i[t]];
      for (int t = 0; t < sup.n_j; ++t) st.ddot_j += J_j[idx_j[t]] * qd[idx_j[t]];
      // The obstacle's side moves with its own velocity, not with joints (J_j = 0).
      if (env) st.ddot_j = p.normal.dot(p.velocity_b);
      if (st.field.F > 0.0 || st.field.k > 0.0) {
        st.minv_i = inverseReflectedMass(d.Minv, J_i, idx_i, sup.n_i);  // Eq. (18)
        st.minv_j = inverseReflectedMass(d.Minv, J_j, idx_j, sup.n_j);  // 0 for an obstacle
        pairDamping(st.minv_i, st.minv_j, st.field.k, zeta, st.D);      // Eqs. (11), (21), (22)
        const double f_i =
            w * (-st.field.F - (st.D(0, 0) * st.ddot_i + st.D(0, 1) * st.ddot_j));  // Eq. (23)
        const double f_j = w * (st.field.F - (st.D(1, 0) * st.ddot_i + st.D(1, 1) * st.ddot_j));
        for (int t = 0; t < sup.n_i; ++t) d.tau_coll[idx_i[t]] += f_i * J_i[idx_i[t]];
        for (int t = 0; t < sup.n_j; ++t) d.tau_coll[idx_j[t]] += f_j * J_j[idx_j[t]];
      }
      pairProjectorTwoRow(J_i, J_j, st.a_des, c.rank, Vp, st.dirs, idx);  // Eqs. (42)-(44)
    } else {
      // J_rel = J_j - J_i = d(d_ij)/dq, stored in row 2s (J_i and J_j have disjoint joints).
      for (int t = 0; t < sup.n_i; ++t) J_i[idx_i[t]] = -J_i[idx_i[t]];
      for (int t = 0; t < sup.n_j; ++t) {
        J_i[idx_j[t]] = J_j[idx_j[t]];
        J_j[idx_j[t]] = 0.0;
      }
      auto J_rel = d.J_rows.row(2 * s);
      for (const int k : idx) st.ddot_j += J_rel[k] * qd[k];
      if (env) st.ddot_j += p.normal.dot(p.velocity_b);
      if (st.field.F > 0.0 || st.field.k > 0.0) {
        st.minv_i = inverseReflectedMass(d.Minv, J_rel, sup.idx, sup.size());
        st.D(0, 0) = relativeDamping(st.minv_i, st.field.k, zeta);
        const double f = w * (st.field.F - st.D(0, 0) * st.ddot_j);
        for (const int k : idx) d.tau_coll[k] += f * J_rel[k];
      }
      pairProjectorRelative(J_rel, st.a_des, c.rank, Vp, st.dirs);
    }
    if (c.mode == ProjectionMode::Classical) {
      // Eqs. (24)-(31): J_c = (F/F_max) [J_i; J_j], hard threshold eps on its singular values.
      if (projects)
        classicalActivation(w * st.field.F / potential.F_max, c.classical_epsilon, st.dirs);
      else
        st.dirs.count = 0;
      st.a_des = st.dirs.count > 0 ? st.dirs.a[0] : 0.0;
    }
  }

  // --- Level a: joint-limit avoidance.
  jointLimitAvoidance(model, d.Minv, c.joint_limits, q, qd, d.tau_a, d.a_joint);

  // --- Level b: Cartesian impedance, posture in its null space.
  d.tau_b.setZero();
  d.tau_posture.setZero();
  bool impedance_ok = true;
  if (c.cartesian.enabled) {
    impedance_ok = cartesianImpedance(model, d.model_data, d.Minv, d.tcp_link, c.cartesian,
                                      targets.cartesian, qd, d.cartesian, d.tau_imp);
    d.tau_b += d.tau_imp;
  }
  if (!impedance_ok) {
    // No damping design for the impedance, and its null space (for the posture) is unknown:
    // level b is dropped (torque_law.hpp), tau_imp is already 0.
    d.faults |= kImpedanceFailed;
    ++d.impedance_fault_cycles;
  } else if (c.posture.enabled && targets.q_posture != nullptr) {
    postureTorque(c.posture, d.model_data.M, q, *targets.q_posture, qd, d.tau_posture);
    if (c.cartesian.enabled) projectImpedanceNullSpace(d.Minv, d.cartesian, d.tau_posture);
    d.tau_b += d.tau_posture;
  }

  // --- Eq. (45): prod_i N_i tau_b, lowest priority first so N_1 acts last.
  d.tau_b_proj = d.tau_b;
  for (int s = d.n_pairs - 1; s >= 0; --s) {
    const PairStatus& st = d.pairs[static_cast<std::size_t>(s)];
    const std::span<const int> idx(
        d.support.data() + static_cast<std::size_t>(s) * static_cast<std::size_t>(d.nv),
        static_cast<std::size_t>(st.n_support_i + st.n_support_j));
    applyProjector(d.V.middleCols(2 * s, 2), st.dirs, d.tau_b_proj, idx);
  }
  const double nb = d.tau_b.norm();
  d.r_sec = !impedance_ok ? 0.0 : nb > 0.0 ? d.tau_b_proj.norm() / nb : 1.0;

  // tau_cmd = tau_g + tau_a + N_a (tau_coll + prod N_i tau_b)
  d.tau_cmd = d.tau_coll + d.tau_b_proj;
  applyJointLimitProjector(d.a_joint, d.tau_cmd);
  d.tau_cmd += d.tau_g;
  d.tau_cmd += d.tau_a;
  return d.tau_cmd;
}

}  // namespace tauguard::controller

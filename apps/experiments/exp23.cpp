// Experiments #2 and #3 (Sec. VI, Table III, Figs. 13, 14, 16, 17): the Cartesian impedance of
// the right TCP below the self-collision avoidance, in process or as the real processes.
#include <algorithm>
#include <cmath>
#include <limits>

#include "controller/parameters.hpp"
#include "controller/transition_shaping.hpp"
#include "apps/experiments/humanoid.hpp"
#include "apps/launch/run_record.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::experiments {

namespace {

constexpr double kDt = 0.001;

/// The law's slot of the pair between two links this cycle (-1: not in range).
int slotOf(const controller::LawData& law, const collision::DistanceReport& rep, int la, int lb) {
  for (int s = 0; s < law.n_pairs; ++s) {
    const ContactPair& cp = rep.pairs[static_cast<std::size_t>(law.pairs[static_cast<std::size_t>(s)].input_index)];
    if ((cp.link_a == la && cp.link_b == lb) || (cp.link_a == lb && cp.link_b == la)) return s;
  }
  return -1;
}

bool allInactive(const controller::LawData& law) {
  for (int s = 0; s < law.n_pairs; ++s) {
    const auto& st = law.pairs[static_cast<std::size_t>(s)];
    if (st.a_des != 0.0 || st.dirs.a[0] != 0.0 || st.dirs.a[1] != 0.0) return false;
  }
  return true;
}

/// sum_k a_k v_k v_k^T x for the slot's directions (the projector's removed part).
Eigen::VectorXd removed(const Eigen::MatrixXd& V, const double a[2], int count, const Eigen::VectorXd& x) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(x.size());
  for (int k = 0; k < count; ++k) r += a[k] * V.col(k) * V.col(k).dot(x);
  return r;
}

int rightArmFirst(const model::Model& m) {
  for (int k = 0; k < m.nv; ++k)
    if (m.joints[static_cast<std::size_t>(k)].name == "right_arm_joint_1") return k;
  throw std::runtime_error("right_arm_joint_1 not in the model");
}

std::string modeName(const RunMode& m) { return m.services ? "services" : "inproc"; }

}  // namespace

// ============================================================================ Experiment #2

Exp2Data computeExp2(const Exp2Params& prm) {
  Exp2Data d;
  d.params = prm;
  RunSpec spec;
  spec.scene = prm.scene.empty() ? experimentConfig("exp2_scene.yaml") : prm.scene;
  spec.controller = prm.controller.empty() ? experimentConfig("exp2.yaml") : prm.controller;
  spec.duration = prm.duration;
  const controller::Config cfg = controller::loadConfigFile(spec.controller);
  const double z1 = cfg.shaping.z1, z2 = cfg.shaping.z2;
  d.N_prime_max = controller::maxSlope(cfg.shaping);
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  const model::Model& m = setup.model;
  const int lh = m.linkIndex("left_hand"), rh = m.linkIndex("right_hand"), tcp = m.linkIndex("right_tcp");
  const int ra = rightArmFirst(m);
  cli::LinkDistance hands(setup, "left_hand", "right_hand");
  const double alpha = kDt / (kDt + 1.0 / (2 * M_PI * prm.lowpass_hz));  // first-order low-pass, 20 Hz
  d.min_hand_distance = d.min_any_distance = 1e9;
  Eigen::VectorXd lp, lp_prev, tau_prev, proj_prev, V_prev_removed_basis;
  Eigen::MatrixXd V_prev;
  double a_prev[2] = {0, 0};
  int count_prev = 0;
  bool pair_prev = false;
  double z_prev = std::numeric_limits<double>::quiet_NaN(), t_prev = -1;
  d.run = runSystem(spec, prm.mode, [&](const Cycle& c) {
    const auto& law = c.controller->law();
    const double t = c.t;
    const double h = t_prev >= 0 ? t - t_prev : kDt;  // > dt only where the recording lost a state
    const double dhh = hands(*c.q);
    d.min_hand_distance = std::min(d.min_hand_distance, dhh);
    if (std::isfinite(c.controller->minDistance())) d.min_any_distance = std::min(d.min_any_distance, c.controller->minDistance());
    d.mujoco_contacts += c.mujoco_contacts > 0;
    const int s = slotOf(law, *c.report, lh, rh);
    double a = 0, F = 0;
    Eigen::MatrixXd V;
    double av[2] = {0, 0};
    int count = 0;
    if (s >= 0) {
      const auto& st = law.pairs[static_cast<std::size_t>(s)];
      a = st.a_des;
      F = st.field.F;
      V = law.V.middleCols(2 * s, 2);
      count = st.dirs.count;
      av[0] = st.dirs.a[0];
      av[1] = st.dirs.a[1];
    }
    d.max_activation = std::max(d.max_activation, a);
    const Eigen::VectorXd& tau = law.tau_b;
    const Eigen::VectorXd& proj = law.tau_b_proj;
    // r_sec
    if (allInactive(law)) {
      ++d.free_cycles;
      d.max_r_sec_dev_free = std::max(d.max_r_sec_dev_free, std::abs(law.r_sec - 1.0));
    } else if (law.r_sec < d.min_r_sec) {
      d.min_r_sec = law.r_sec;
      d.min_r_sec_t = t;
    }
    // Tracking
    const double e = (c.controller->target().p - model::linkPlacement(m, law.model_data, tcp).p).norm();
    if (e > d.max_tracking_error) {
      d.max_tracking_error = e;
      d.max_tracking_error_t = t;
    }
    d.final_tracking_error = e;
    // Rates: the filtered projected torque, and the terms of the bound.
    if (lp.size() == 0) lp = proj;
    else lp += alpha * (proj - lp);
    Eigen::VectorXd rate = Eigen::VectorXd::Zero(7);
    if (tau_prev.size()) {
      rate = (lp - lp_prev).segment(ra, 7) / h;
      const double peak = rate.cwiseAbs().maxCoeff();
      if (peak > d.peak_torque_rate) {
        d.peak_torque_rate = peak;
        d.peak_torque_rate_t = t;
      }
      d.peak_torque_rate_raw = std::max(d.peak_torque_rate_raw, (proj - proj_prev).norm() / h);
      d.max_tau_sec_rate = std::max(d.max_tau_sec_rate, (tau - tau_prev).norm() / h);
      // Only one pair projects in Exp. #2 (collision.project): N = I - sum a_i v_i v_i^T.
      if (s >= 0 && pair_prev) {
        const double zdot = std::abs(dhh - z_prev) / h;
        if (z_prev < z2 || dhh < z2) d.max_zdot = std::max(d.max_zdot, zdot);  // in (or entering) the transition
        double da[2] = {av[0] - a_prev[0], av[1] - a_prev[1]};
        d.max_shaping_term = std::max(d.max_shaping_term, removed(V, da, count, tau_prev).norm() / h);
        const Eigen::VectorXd rot = removed(V, a_prev, count, tau_prev) - removed(V_prev, a_prev, count_prev, tau_prev);
        d.max_direction_term = std::max(d.max_direction_term, rot.norm() / h);
      }
    }
    if (s >= 0 && dhh < z2 && dhh > 0.0) {
      Eigen::VectorXd along = V.leftCols(count).transpose() * tau;
      d.max_tau_along = std::max(d.max_tau_along, along.norm());
    }
    lp_prev = lp;
    tau_prev = tau;
    proj_prev = proj;
    V_prev = V;
    a_prev[0] = av[0];
    a_prev[1] = av[1];
    count_prev = count;
    pair_prev = s >= 0;
    z_prev = dhh;
    t_prev = t;
    (void)z1;
    d.t.push_back(t);
    d.d_hh.push_back(dhh);
    d.F_hh.push_back(F);
    d.a_hh.push_back(a);
    d.r_sec.push_back(law.r_sec);
    d.tau_sec_norm.push_back(tau.segment(ra, 7).norm());
    d.tau_proj_norm.push_back(proj.segment(ra, 7).norm());
    d.err.push_back(e);
    d.tau_sec_arm.push_back(tau.segment(ra, 7));
    d.tau_proj_arm.push_back(proj.segment(ra, 7));
    d.tau_rate_arm.push_back(rate);
    d.tau_cmd_arm.push_back(law.tau_cmd.segment(ra, 7));
  });
  d.bound_39 = d.N_prime_max * d.max_zdot * d.max_tau_along;
  d.torque_rate_bound = d.bound_39 + d.max_tau_sec_rate + d.max_direction_term;
  return d;
}

ExperimentResult runExp2(const OutputOptions& out, const RunMode& mode) {
  ExperimentResult r;
  r.name = "exp2";
  r.title = "Exp. #2 (Sec. VI, Table III #2, Figs. 13-15): the right TCP 0.8 m past the left hand and back";
  r.mode = modeName(mode);
  Exp2Params p;
  p.mode = mode;
  if (!out.dir.empty() && mode.services) p.mode.log_dir = out.dir + "/logs";
  const Exp2Data d = computeExp2(p);
  checkRun(d.run, r);
  r.metric("min_hand_distance", d.min_hand_distance, "m", "> 0 (Fig. 13: the hand is repelled)");
  r.metric("min_pair_distance", d.min_any_distance, "m", "> 0");
  r.metric("max_activation", d.max_activation, "", "transition entered (Fig. 13 right/top)");
  r.metric("peak_torque_rate_lp20", d.peak_torque_rate, "Nm/s", "< 60 Nm/s (Fig. 14)");
  r.metric("peak_torque_rate_lp20_t", d.peak_torque_rate_t, "s");
  r.metric("peak_torque_rate_raw", d.peak_torque_rate_raw, "Nm/s");
  r.metric("N_prime_max", d.N_prime_max, "1/m", "18.8 (Table III)");
  r.metric("max_zdot", d.max_zdot, "m/s");
  r.metric("max_tau_sec_along", d.max_tau_along, "Nm");
  r.metric("bound_39", d.bound_39, "Nm/s", "Eq. (39)");
  r.metric("max_shaping_term", d.max_shaping_term, "Nm/s");
  r.metric("max_impedance_rate", d.max_tau_sec_rate, "Nm/s");
  r.metric("max_direction_term", d.max_direction_term, "Nm/s");
  r.metric("torque_rate_bound", d.torque_rate_bound, "Nm/s");
  r.metric("min_r_sec", d.min_r_sec, "", "dips while the pair is active (Fig. 14 bottom)");
  r.metric("min_r_sec_t", d.min_r_sec_t, "s");
  r.metric("max_tracking_error", d.max_tracking_error, "m", "grows with the penetration (Fig. 13 left)");
  r.metric("max_tracking_error_t", d.max_tracking_error_t, "s");
  r.metric("final_tracking_error", d.final_tracking_error, "m", "small steady-state error (PD, no feed-forward)");
  r.check("no collision: hand-hand distance > 0, every pair > 0" + std::string(mode.services ? "" : ", no MuJoCo contact"),
          d.min_hand_distance > 0 && d.min_any_distance > 0 && d.mujoco_contacts == 0,
          "min hand-hand " + fmt(d.min_hand_distance) + " m, min pair " + fmt(d.min_any_distance) + " m, contact cycles " + fmt(d.mujoco_contacts, 3));
  r.check("the hand pair enters the transition", d.max_activation > 0.05, "max activation " + fmt(d.max_activation));
  r.check("the activation term stays within Eq. (39): N'max |z'|max |V^T tau_sec|max", d.max_shaping_term <= d.bound_39 * (1 + 1e-9),
          fmt(d.max_shaping_term) + " <= " + fmt(d.N_prime_max) + " x " + fmt(d.max_zdot) + " m/s x " + fmt(d.max_tau_along) + " Nm = " + fmt(d.bound_39) + " Nm/s");
  r.check("peak |d LP20(tau_sec,proj)/dt| within (39) + the impedance's rate + the direction term", d.peak_torque_rate <= d.torque_rate_bound,
          fmt(d.peak_torque_rate) + " <= " + fmt(d.bound_39) + " + " + fmt(d.max_tau_sec_rate) + " + " + fmt(d.max_direction_term) + " = " + fmt(d.torque_rate_bound) + " Nm/s");
  r.check("r_sec = 1 (1e-6) whenever every activation is 0", d.free_cycles > 0 && d.max_r_sec_dev_free <= 1e-6,
          fmt(static_cast<double>(d.free_cycles), 6) + " cycles, max |r_sec - 1| = " + fmt(d.max_r_sec_dev_free, 3));
  r.discussion =
      "Table III #2 with `collision.project: [[left_hand, right_hand]]` (only the hand pair projects the impedance; every pair repels). "
      "The right TCP moves 0.80 m in 2 s (cubic, peak 0.60 m/s) toward and over the left hand and back; the other joints are held by the "
      "posture task in the impedance's null space (the paper: brakes; the sim_bridge has none, and the same set-up runs in both modes). "
      "Torque rate: tau_sec,proj of the right arm, first-order 20 Hz low-pass, one-sample difference, max over joints and time. The bound: "
      "the discrete form of (36), tau_p[k]-tau_p[k-1] = N[k] (tau[k]-tau[k-1]) - sum (a[k]-a[k-1]) v v^T tau[k-1] - sum a[k-1] (v v^T[k] - v v^T[k-1]) tau[k-1]; "
      "the middle term is <= N'max |z'|max |V^T tau_sec|max (Eq. (39), all measured in the run), the first <= the impedance's own rate, "
      "the last (the constraint directions turning with the arm) is not in (39) and is measured. A first-order low-pass does not raise the "
      "peak of a rate, so the filtered peak is within the unfiltered bound.";
  if (!out.dir.empty()) {
    Table t;
    t.columns = {"t", "d_hh", "F_hh", "a_hh", "err", "r_sec", "tau_sec_norm", "tau_proj_norm"};
    for (const char* c : {"tau_sec_", "tau_proj_", "rate_", "tau_cmd_"})
      for (int j = 1; j <= 7; ++j) t.columns.push_back(c + std::to_string(j));
    for (std::size_t k = 0; k < d.t.size(); ++k) {
      std::vector<double> row{d.t[k], d.d_hh[k], d.F_hh[k], d.a_hh[k], d.err[k], d.r_sec[k], d.tau_sec_norm[k], d.tau_proj_norm[k]};
      for (const auto* v : {&d.tau_sec_arm[k], &d.tau_proj_arm[k], &d.tau_rate_arm[k], &d.tau_cmd_arm[k]})
        for (int j = 0; j < 7; ++j) row.push_back((*v)[j]);
      t.add(row);
    }
    writeTable(out, "exp2.csv", t, r);
    auto seven = [](int first, const std::string& lab) {
      std::string s = "plot ";
      for (int j = 0; j < 7; ++j) s += std::string(j ? ", " : "") + "'exp2.csv' u 1:" + std::to_string(first + j) + " w l t '" + lab + std::to_string(j + 1) + "'";
      return s + "\n";
    };
    std::string g = gnuplotHeader(1200, 800);
    g += "set output 'exp2_fig13.png'\nset multiplot layout 2,2 title 'Exp. #2 (Fig. 13)'\n"
         "set ylabel 'F_{rep} hand-hand [N]'\nplot 'exp2.csv' u 1:3 w l lw 2 t 'F_{rep}'\n"
         "set ylabel 'activation a_{hh}'\nset yrange [-0.05:1.05]\nplot 'exp2.csv' u 1:4 w l lw 2 t 'a = 1 - N_{des}(d)'\nset autoscale y\n"
         "set ylabel '[m]'\nplot 'exp2.csv' u 1:2 w l lw 2 t 'd hand-hand', '' u 1:5 w l lw 2 t '|x_d - x| right TCP', 0.10 dt 2 t 'd0', 0.05 dt 3 t 'z1', 0.13 dt 3 t 'z2'\n"
         "set ylabel '{/Symbol t}_{cmd} right arm [Nm]'\n" + seven(30, "j") + "unset multiplot\n";
    g += "set output 'exp2_fig14.png'\nset multiplot layout 4,1 title 'Exp. #2 (Fig. 14)'\n"
         "set ylabel '{/Symbol t}_{sec} [Nm]'\n" + seven(9, "j") + "set ylabel '{/Symbol t}_{sec,proj} [Nm]'\n" + seven(16, "j") +
         "set ylabel 'd/dt LP_{20Hz} [Nm/s]'\n" + seven(23, "j") +
         "set ylabel 'r_{sec}'\nset yrange [0:1.1]\nplot 'exp2.csv' u 1:6 w l lw 2 t 'r_{sec}'\nunset multiplot\n";
    plot(out, "exp2", g, {"exp2_fig13.png", "exp2_fig14.png"}, r);
  }
  return r;
}

// ============================================================================ Experiment #3

Exp3Data computeExp3(const Exp3Params& prm) {
  Exp3Data d;
  d.params = prm;
  RunSpec spec;
  spec.scene = prm.scene.empty() ? experimentConfig("exp3_scene.yaml") : prm.scene;
  spec.controller = prm.controller.empty() ? experimentConfig("exp3.yaml") : prm.controller;
  spec.duration = prm.duration;
  spec.robot = experimentConfig("justin19_exp3.collision.yaml");  // reports up to z2 = 0.18 m + margin
  const controller::Config cfg = controller::loadConfigFile(spec.controller);
  d.N_prime_max = controller::maxSlope(cfg.shaping);
  const collision::RobotSetup setup = collision::loadRobot(spec.robot);
  const model::Model& m = setup.model;
  const int tcp = m.linkIndex("right_tcp"), ra = rightArmFirst(m);
  // cpp 1..3 as in the paper's text (and in collision.project).
  const std::pair<std::string, std::string> names[3] = {{"right_hand", "left_hand"}, {"right_arm_link_7", "left_hand"}, {"right_hand", "left_arm_link_7"}};
  std::vector<cli::LinkDistance> dist;
  int la[3], lb[3];
  for (int i = 0; i < 3; ++i) {
    d.pair_names.push_back(names[i].first + " - " + names[i].second);
    dist.emplace_back(setup, names[i].first, names[i].second);
    la[i] = m.linkIndex(names[i].first);
    lb[i] = m.linkIndex(names[i].second);
    d.min_pair_distance[i] = 1e9;
  }
  cli::LinkDistance hands(setup, "left_hand", "right_hand");
  d.min_any_distance = d.min_hand_distance = 1e9;
  double a_prev[3] = {0, 0, 0}, d_prev[3] = {0, 0, 0}, t_prev = -1;
  double err_sum = 0, sec_sum = 0, proj_sum = 0;
  long hold_n = 0;
  d.run = runSystem(spec, prm.mode, [&](const Cycle& c) {
    const auto& law = c.controller->law();
    const double t = c.t, h = t_prev >= 0 ? t - t_prev : kDt;
    if (std::isfinite(c.controller->minDistance())) d.min_any_distance = std::min(d.min_any_distance, c.controller->minDistance());
    d.min_hand_distance = std::min(d.min_hand_distance, hands(*c.q));
    d.mujoco_contacts += c.mujoco_contacts > 0;
    int slot[3];
    for (int i = 0; i < 3; ++i) {
      slot[i] = slotOf(law, *c.report, la[i], lb[i]);
      const double dgeo = dist[static_cast<std::size_t>(i)](*c.q);
      // The distance the law used: the reported one, shifted when the report overflowed
      // (controller_core.hpp: truncation), so that a = a_des(di) exactly.
      const double di = slot[i] >= 0 ? law.pairs[static_cast<std::size_t>(slot[i])].distance : dgeo;
      const double ai = slot[i] >= 0 ? law.pairs[static_cast<std::size_t>(slot[i])].a_des : 0.0;
      d.min_pair_distance[i] = std::min(d.min_pair_distance[i], dgeo);
      if (i == 0) d.overflow_cycles += law.overflow || c.report->overflow > 0;
      d.max_activation[i] = std::max(d.max_activation[i], ai);
      if (t_prev >= 0) {
        const double da = std::abs(ai - a_prev[i]), dd = std::abs(di - d_prev[i]);
        d.max_activation_step[i] = std::max(d.max_activation_step[i], da);
        if (dd > 0) d.max_step_ratio[i] = std::max(d.max_step_ratio[i], da / dd);
        else if (da > 0) d.max_step_ratio[i] = std::numeric_limits<double>::infinity();
        d.max_ddot[i] = std::max(d.max_ddot[i], dd / h);
      }
      a_prev[i] = ai;
      d_prev[i] = di;
      d.a[i].push_back(ai);
      d.d[i].push_back(di);
    }
    if (slot[0] >= 0 && slot[1] >= 0 && slot[2] >= 0) {
      ++d.cycles_with_all_three;
      d.order_violations += !(slot[0] < slot[1] && slot[1] < slot[2]);
    } else {
      // Whatever is present must still be in that order.
      int last = -1;
      for (int i = 0; i < 3; ++i)
        if (slot[i] >= 0) {
          d.order_violations += slot[i] < last;
          last = slot[i];
        }
    }
    const double e = (c.controller->target().p - model::linkPlacement(m, law.model_data, tcp).p).norm();
    const double ns = law.tau_b.segment(ra, 7).norm(), np = law.tau_b_proj.segment(ra, 7).norm();
    if (t > 1.5 && t < 3.0) {
      err_sum += e;
      sec_sum += ns;
      proj_sum += np;
      ++hold_n;
      d.min_r_sec_hold = std::min(d.min_r_sec_hold, law.r_sec);
    }
    d.final_error = e;
    d.t.push_back(t);
    d.err.push_back(e);
    d.tau_sec_norm.push_back(ns);
    d.tau_proj_norm.push_back(np);
    d.tau_cmd_norm.push_back(law.tau_cmd.segment(ra, 7).norm());
    d.r_sec.push_back(law.r_sec);
    t_prev = t;
  });
  for (int i = 0; i < 3; ++i) d.activation_step_bound[i] = d.N_prime_max * d.max_ddot[i] * kDt;
  if (hold_n) {
    d.steady_error = err_sum / static_cast<double>(hold_n);
    d.tau_sec_hold = sec_sum / static_cast<double>(hold_n);
    d.tau_proj_hold = proj_sum / static_cast<double>(hold_n);
  }
  return d;
}

ExperimentResult runExp3(const OutputOptions& out, const RunMode& mode) {
  ExperimentResult r;
  r.name = "exp3";
  r.title = "Exp. #3 (Sec. VI, Table III #3, Figs. 16, 17): the right TCP commanded into the left hand, three pairs as three priority levels";
  r.mode = modeName(mode);
  Exp3Params p;
  p.mode = mode;
  if (!out.dir.empty() && mode.services) p.mode.log_dir = out.dir + "/logs";
  const Exp3Data d = computeExp3(p);
  checkRun(d.run, r);
  r.metric("min_pair_distance", d.min_any_distance, "m", "> 0: no collision");
  bool continuous = true, entered = true;
  std::string steps;
  for (int i = 0; i < 3; ++i) {
    const std::string k = "cpp" + std::to_string(i + 1);
    r.metric(k + ".min_distance", d.min_pair_distance[i], "m", i == 0 ? "the only pair inside d0 = 0.10 m (Fig. 17)" : "stays outside d0 (Fig. 17)");
    r.metric(k + ".max_activation", d.max_activation[i], "", "partial, none complete (Fig. 17 top)");
    r.metric(k + ".max_activation_step", d.max_activation_step[i], "", "<= N'max |d'|max dt");
    r.metric(k + ".activation_step_bound", d.activation_step_bound[i], "");
    continuous = continuous && d.max_step_ratio[i] <= d.N_prime_max * (1 + 1e-9) && d.max_activation_step[i] <= d.activation_step_bound[i] * (1 + 1e-9);
    entered = entered && d.max_activation[i] > 0;
    steps += (i ? "; " : "") + k + " " + fmt(d.max_activation_step[i], 3) + " <= " + fmt(d.activation_step_bound[i], 3) + " (|da|/|dd| max " +
             fmt(d.max_step_ratio[i], 4) + " <= " + fmt(d.N_prime_max, 3) + ")";
  }
  r.metric("steady_error", d.steady_error, "m", "significant, not zero (Fig. 17 bottom, 1.5 s < t < 3 s)");
  r.metric("final_error", d.final_error, "m", "back at the start pose");
  r.metric("min_r_sec_hold", d.min_r_sec_hold, "", "most of tau_sec filtered after t = 1 s (Fig. 17)");
  r.metric("tau_sec_norm_hold", d.tau_sec_hold, "Nm");
  r.metric("tau_sec_proj_norm_hold", d.tau_proj_hold, "Nm");
  r.metric("N_prime_max", d.N_prime_max, "1/m", "9.4 (Table III)");
  r.metric("overflow_cycles", static_cast<double>(d.overflow_cycles), "", "cycles with more pairs in range than n_p (the law shifts the distances)");
  r.check("no collision: every pair > 0" + std::string(mode.services ? "" : ", no MuJoCo contact"),
          d.min_any_distance > 0 && d.min_hand_distance > 0 && d.mujoco_contacts == 0,
          "min pair " + fmt(d.min_any_distance) + " m, hand-hand " + fmt(d.min_hand_distance) + " m");
  r.check("the impedance yields: steady error > 1 cm and > 3x the free error at the end, < the commanded 0.25 m",
          d.steady_error > 0.01 && d.steady_error > 3 * d.final_error && d.steady_error < 0.25,
          "mean |x_d - x| over 1.5-3 s " + fmt(d.steady_error) + " m, at the end " + fmt(d.final_error) + " m");
  r.check("every level activates (a > 0)", entered,
          "max a " + fmt(d.max_activation[0], 3) + ", " + fmt(d.max_activation[1], 3) + ", " + fmt(d.max_activation[2], 3));
  r.check("activations continuous: |da| <= N'max |dd| each cycle", continuous, steps);
  r.check("priority order cpp 1, 2, 3 (priority: project) in every cycle", d.order_violations == 0,
          fmt(static_cast<double>(d.order_violations), 3) + " violations, " + fmt(static_cast<double>(d.cycles_with_all_three), 6) + " cycles with all three");
  r.discussion =
      "Table III #3, `priority: project` with the project list cpp 1 right hand - left hand, cpp 2 right wrist - left hand, cpp 3 right hand - "
      "left wrist (the paper's text; Fig. 17's caption swaps 2 and 3). The right TCP is commanded 0.25 m into the left hand within 1.5 s, "
      "held until 3 s, then back in 1.5 s; the other joints are held by the posture task (no brakes in the sim_bridge). Continuity: with "
      "the cubic shaping, |a[k] - a[k-1]| <= N'max |d[k] - d[k-1]| by the mean value theorem, so a one-cycle step is bounded by N'max |d'|max dt.";
  if (!out.dir.empty()) {
    Table t;
    t.columns = {"t", "a1", "a2", "a3", "d1", "d2", "d3", "tau_sec_norm", "tau_proj_norm", "tau_cmd_norm", "err", "r_sec"};
    for (std::size_t k = 0; k < d.t.size(); ++k)
      t.add({d.t[k], d.a[0][k], d.a[1][k], d.a[2][k], d.d[0][k], d.d[1][k], d.d[2][k], d.tau_sec_norm[k], d.tau_proj_norm[k], d.tau_cmd_norm[k], d.err[k], d.r_sec[k]});
    writeTable(out, "exp3.csv", t, r);
    std::string g = gnuplotHeader(1000, 1000);
    g += "set output 'exp3_fig17.png'\nset multiplot layout 4,1 title 'Exp. #3 (Fig. 17)'\n"
         "set ylabel 'activation'\nset yrange [-0.05:1.05]\nplot 'exp3.csv' u 1:2 w l lw 2 t 'cpp1 rhand-lhand', '' u 1:3 w l lw 2 t 'cpp2 rwrist-lhand', '' u 1:4 w l lw 2 t 'cpp3 rhand-lwrist'\nset autoscale y\n"
         "set ylabel 'd [m]'\nplot 'exp3.csv' u 1:5 w l lw 2 t 'cpp1', '' u 1:6 w l lw 2 t 'cpp2', '' u 1:7 w l lw 2 t 'cpp3', 0.10 dt 2 t 'd0', 0.02 dt 3 t 'z1', 0.18 dt 3 t 'z2'\n"
         "set ylabel '[Nm]'\nplot 'exp3.csv' u 1:8 w l lw 2 t '|{/Symbol t}_{sec}|', '' u 1:9 w l lw 2 t '|{/Symbol t}_{sec,proj}|', '' u 1:10 w l t '|{/Symbol t}_{cmd}| right arm'\n"
         "set ylabel '|x_d - x| [m]'\nplot 'exp3.csv' u 1:11 w l lw 2 t 'right TCP error'\nunset multiplot\n";
    plot(out, "exp3", g, {"exp3_fig17.png"}, r);
  }
  return r;
}

}  // namespace tauguard::experiments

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
    const ContactPair& cp =
        rep.pairs[static_cast<std::size_t>(law.pairs[static_cast<std::size_t>(s)].input_index)];
    if ((cp.link_a == la && cp.link_b == lb) || (cp.link_a == lb && cp.link_b == la)) return s;
  }
  return -1;
}

double tau_b_sq(const controller::LawData& law) {
  return law.tau_b.squaredNorm();
}

bool allInactive(const controller::LawData& law) {
  for (int s = 0; s < law.n_pairs; ++s) {
    const auto& st = law.pairs[static_cast<std::size_t>(s)];
    if (st.a_des != 0.0 || st.dirs.a[0] != 0.0 || st.dirs.a[1] != 0.0) return false;
  }
  return true;
}

/// sum_k a_k v_k v_k^T x for the slot's directions (the projector's removed part).
Eigen::VectorXd removed(const Eigen::MatrixXd& V, const double a[2], int count,
                        const Eigen::VectorXd& x) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(x.size());
  for (int k = 0; k < count; ++k) r += a[k] * V.col(k) * V.col(k).dot(x);
  return r;
}

int rightArmFirst(const model::Model& m) {
  for (int k = 0; k < m.nv; ++k)
    if (m.joints[static_cast<std::size_t>(k)].name == "right_arm_joint_1") return k;
  throw std::runtime_error("right_arm_joint_1 not in the model");
}

std::string modeName(const RunMode& m) {
  return m.services ? "services" : "inproc";
}

/// Second-order Butterworth low-pass (bilinear transform) on a vector, for comparing filters.
struct Butterworth2 {
  double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  Eigen::VectorXd x1, x2, y1, y2;
  Butterworth2(double fc, double dt) {
    const double K = std::tan(M_PI * fc * dt), n = 1.0 / (1.0 + std::sqrt(2.0) * K + K * K);
    b0 = K * K * n;
    b1 = 2.0 * b0;
    b2 = b0;
    a1 = 2.0 * (K * K - 1.0) * n;
    a2 = (1.0 - std::sqrt(2.0) * K + K * K) * n;
  }
  const Eigen::VectorXd& operator()(const Eigen::VectorXd& x) {
    if (y1.size() == 0) x1 = x2 = y1 = y2 = x;  // start at rest on the first sample
    Eigen::VectorXd y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    return y1;
  }
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  const int lh = m.linkIndex("left_hand"), rh = m.linkIndex("right_hand"),
            tcp = m.linkIndex("right_tcp");
  const int ra = rightArmFirst(m);
  cli::LinkDistance hands(setup, "left_hand", "right_hand");
  const double alpha =
      kDt / (kDt + 1.0 / (2 * M_PI * prm.lowpass_hz));  // first-order low-pass, 20 Hz
  const double alpha10 = kDt / (kDt + 1.0 / (2 * M_PI * 10.0));
  Butterworth2 bw(prm.lowpass_hz, kDt);
  d.min_hand_distance = d.min_any_distance = 1e9;
  Eigen::VectorXd lp, lp_prev, tau_prev, proj_prev, V_prev_removed_basis;
  Eigen::VectorXd lp_sec, lp_sec_prev, lp10, lp10_prev, bw_prev;
  double z_law_prev = kNaN, a_des_prev = 0;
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
    if (std::isfinite(c.controller->minDistance()))
      d.min_any_distance = std::min(d.min_any_distance, c.controller->minDistance());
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
    // r_sec, and what it must be if only the hand pair filters level b: with N = I - sum a_k v_k
    // v_k^T (orthonormal v_k), |N tau|^2 = |tau|^2 - sum a_k (2 - a_k) (v_k^T tau)^2.
    const bool inactive = allInactive(law);
    if (inactive)
      ++d.free_cycles;
    else if (law.r_sec < d.min_r_sec) {
      d.min_r_sec = law.r_sec;
      d.min_r_sec_t = t;
    }
    {
      const double n2 = tau_b_sq(law);
      double removed_sq = 0;
      for (int k = 0; k < count; ++k)
        removed_sq += av[k] * (2.0 - av[k]) * std::pow(V.col(k).dot(law.tau_b), 2);
      d.r_sec_expected.push_back(law.faults != 0 ? kNaN
                                 : n2 > 0        ? std::sqrt(std::max(0.0, 1.0 - removed_sq / n2))
                                                 : 1.0);
    }
    const double z_law = s >= 0 ? law.pairs[static_cast<std::size_t>(s)].distance : kNaN;
    // Tracking
    const double e =
        (c.controller->target().p - model::linkPlacement(m, law.model_data, tcp).p).norm();
    if (e > d.max_tracking_error) {
      d.max_tracking_error = e;
      d.max_tracking_error_t = t;
    }
    d.final_tracking_error = e;
    // Rates: the filtered projected torque, and the terms of the bound.
    if (lp.size() == 0) {
      lp = proj;
      lp_sec = tau;
      lp10 = proj;
    } else {
      lp += alpha * (proj - lp);
      lp_sec += alpha * (tau - lp_sec);
      lp10 += alpha10 * (proj - lp10);
    }
    const Eigen::VectorXd bw_out = bw(proj);
    Eigen::VectorXd rate = Eigen::VectorXd::Zero(7);
    double shaping_term = kNaN, shaping_bound = kNaN;
    if (tau_prev.size()) {
      rate = (lp - lp_prev).segment(ra, 7) / h;
      const Eigen::VectorXd rate_sec = (lp_sec - lp_sec_prev).segment(ra, 7) / h;
      int j_peak = 0;
      const double peak = rate.cwiseAbs().maxCoeff(&j_peak);
      if (peak > d.peak_torque_rate) {
        d.peak_torque_rate = peak;
        d.peak_torque_rate_t = t;
        d.peak_torque_rate_joint = j_peak + 1;
      }
      for (int j = 0; j < 7; ++j) {
        d.peak_rate_proj_joint[static_cast<std::size_t>(j)] =
            std::max(d.peak_rate_proj_joint[static_cast<std::size_t>(j)], std::abs(rate[j]));
        d.peak_rate_sec_joint[static_cast<std::size_t>(j)] =
            std::max(d.peak_rate_sec_joint[static_cast<std::size_t>(j)], std::abs(rate_sec[j]));
      }
      d.peak_torque_rate_j123 =
          std::max(d.peak_torque_rate_j123, rate.head(3).cwiseAbs().maxCoeff());
      d.peak_torque_rate_sec = std::max(d.peak_torque_rate_sec, rate_sec.cwiseAbs().maxCoeff());
      if (inactive) d.peak_torque_rate_free = std::max(d.peak_torque_rate_free, peak);
      d.peak_torque_rate_lp10 = std::max(
          d.peak_torque_rate_lp10, ((lp10 - lp10_prev).segment(ra, 7) / h).cwiseAbs().maxCoeff());
      d.peak_torque_rate_bw2 = std::max(
          d.peak_torque_rate_bw2, ((bw_out - bw_prev).segment(ra, 7) / h).cwiseAbs().maxCoeff());
      d.peak_torque_rate_raw = std::max(d.peak_torque_rate_raw, (proj - proj_prev).norm() / h);
      d.max_tau_sec_rate = std::max(d.max_tau_sec_rate, (tau - tau_prev).norm() / h);
      // Only one pair projects in Exp. #2 (collision.project): N = I - sum a_i v_i v_i^T.
      if (s >= 0 && pair_prev) {
        const double zdot = std::abs(dhh - z_prev) / h;
        if (z_prev < z2 || dhh < z2)
          d.max_zdot = std::max(d.max_zdot, zdot);  // in (or entering) the transition
        double da[2] = {av[0] - a_prev[0], av[1] - a_prev[1]};
        const double term = removed(V, da, count, tau_prev).norm() / h;
        d.max_shaping_term = std::max(d.max_shaping_term, term);
        // Eq. (39) per cycle, where every direction's activation is a_des itself (rank weight 1
        // at both samples, null_space_projector.hpp), so |da_k| = |da_des| <= N'max |dz|.
        bool regular = count == count_prev && count > 0;
        for (int k = 0; k < count && regular; ++k) regular = av[k] == a && a_prev[k] == a_des_prev;
        if (regular && std::isfinite(z_law_prev)) {
          shaping_term = term;
          shaping_bound = d.N_prime_max * std::abs(z_law - z_law_prev) / h *
                          (V.leftCols(count).transpose() * tau_prev).norm();
        }
        const Eigen::VectorXd rot =
            removed(V, a_prev, count, tau_prev) - removed(V_prev, a_prev, count_prev, tau_prev);
        d.max_direction_term = std::max(d.max_direction_term, rot.norm() / h);
      }
    }
    if (s >= 0 && dhh < z2 && dhh > 0.0) {
      Eigen::VectorXd along = V.leftCols(count).transpose() * tau;
      d.max_tau_along = std::max(d.max_tau_along, along.norm());
    }
    d.z_law.push_back(z_law);
    d.shaping_term.push_back(shaping_term);
    d.shaping_bound.push_back(shaping_bound);
    z_law_prev = z_law;
    a_des_prev = a;
    lp_prev = lp;
    lp_sec_prev = lp_sec;
    lp10_prev = lp10;
    bw_prev = bw_out;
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
  r.title =
      "Exp. #2 (Sec. VI, Table III #2, Figs. 13-15): the right TCP 0.8 m past the left hand and "
      "back";
  r.mode = modeName(mode);
  Exp2Params p;
  p.mode = mode;
  if (!out.dir.empty() && mode.services) p.mode.log_dir = out.dir + "/logs";
  const Exp2Data d = computeExp2(p);
  const Exp2Data slow = computeExp2Slow(p.mode);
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
  r.metric("torque_rate_bound", d.torque_rate_bound, "Nm/s",
           "sum of the three terms' run maxima (information, not a check)");
  r.metric("peak_torque_rate_joint", d.peak_torque_rate_joint, "",
           "Fig. 14: mainly the first arm joints");
  r.metric("peak_torque_rate_lp20_j123", d.peak_torque_rate_j123, "Nm/s",
           "joints 1-3, the curves Fig. 14 draws");
  r.metric("peak_tau_sec_rate_lp20", d.peak_torque_rate_sec, "Nm/s",
           "the impedance before projection (not in the paper)");
  r.metric("peak_torque_rate_lp20_free", d.peak_torque_rate_free, "Nm/s",
           "while every activation is 0");
  r.metric("peak_torque_rate_bw2_20", d.peak_torque_rate_bw2, "Nm/s",
           "2nd-order Butterworth 20 Hz instead");
  r.metric("peak_torque_rate_lp10", d.peak_torque_rate_lp10, "Nm/s", "1st order, 10 Hz");
  for (int j = 0; j < 7; ++j) {
    r.metric("peak_torque_rate_lp20.j" + std::to_string(j + 1),
             d.peak_rate_proj_joint[static_cast<std::size_t>(j)], "Nm/s");
    r.metric("peak_tau_sec_rate_lp20.j" + std::to_string(j + 1),
             d.peak_rate_sec_joint[static_cast<std::size_t>(j)], "Nm/s");
  }
  r.metric("min_r_sec", d.min_r_sec, "", "dips while the pair is active (Fig. 14 bottom)");
  r.metric("min_r_sec_t", d.min_r_sec_t, "s");
  r.metric("max_tracking_error", d.max_tracking_error, "m",
           "grows with the penetration (Fig. 13 left)");
  r.metric("max_tracking_error_t", d.max_tracking_error_t, "s");
  r.metric("final_tracking_error", d.final_tracking_error, "m",
           "small steady-state error (PD, no feed-forward)");
  r.check("no collision: hand-hand distance > 0, every pair > 0" +
              std::string(mode.services ? "" : ", no MuJoCo contact"),
          d.min_hand_distance > 0 && d.min_any_distance > 0 && d.mujoco_contacts == 0,
          "min hand-hand " + fmt(d.min_hand_distance) + " m, min pair " + fmt(d.min_any_distance) +
              " m, contact cycles " + fmt(d.mujoco_contacts, 3));
  r.check("the hand pair enters the transition", d.max_activation > 0.05,
          "max activation " + fmt(d.max_activation));
  r.check(exp2ActivationSlopeCheck(d));
  r.check(exp2ShapingTermCheck(d));
  r.check(exp2RsecCheck(d));
  r.metric("slow.peak_torque_rate_lp20", slow.peak_torque_rate, "Nm/s",
           "< 60 Nm/s (Fig. 14), same path at peak 0.40 m/s");
  r.metric("slow.peak_tau_sec_rate_lp20", slow.peak_torque_rate_sec, "Nm/s",
           "the impedance before projection");
  r.metric("slow.min_hand_distance", slow.min_hand_distance, "m", "> 0");
  r.metric("slow.max_activation", slow.max_activation, "");
  {
    // The same checks on the slow run, named as such, and the paper's 60 Nm/s on it.
    ExperimentResult sr;
    checkRun(slow.run, sr);
    sr.check("no collision, the hand pair enters the transition",
             slow.min_hand_distance > 0 && slow.min_any_distance > 0 && slow.mujoco_contacts == 0 &&
                 slow.max_activation > 0.05,
             "min hand-hand " + fmt(slow.min_hand_distance) + " m, min pair " +
                 fmt(slow.min_any_distance) + " m, max activation " + fmt(slow.max_activation));
    sr.check(exp2ActivationSlopeCheck(slow));
    sr.check(exp2ShapingTermCheck(slow));
    sr.check(exp2RsecCheck(slow));
    for (auto& c : sr.checks) r.check("slow run (peak 0.40 m/s): " + c.name, c.passed, c.detail);
    r.check(exp2PaperTorqueRateCheck(slow));
  }
  for (auto& c : exp2Claims(d, slow)) r.claim(std::move(c));
  r.discussion =
      "Table III #2 with `collision.project: [[left_hand, right_hand]]` (only the hand pair "
      "projects the impedance; every pair repels). "
      "The right TCP moves 0.80 m in 2 s (cubic, peak 0.60 m/s) toward and over the left hand and "
      "back; the other joints are held by the "
      "posture task in the impedance's null space (the paper: brakes; the sim_bridge has none, and "
      "the same set-up runs in both modes). "
      "Torque rate: tau_sec,proj of the right arm, first-order 20 Hz low-pass, one-sample "
      "difference, max over joints and time. "
      "The discrete form of (36), tau_p[k]-tau_p[k-1] = N[k] (tau[k]-tau[k-1]) - sum (a[k]-a[k-1]) "
      "v v^T tau[k-1] - sum a[k-1] (v v^T[k] - v v^T[k-1]) tau[k-1], "
      "splits the rate into the impedance's own rate, the activation term and the turning of the "
      "constraint directions; only the "
      "activation term is what (39) bounds, and it is checked cycle by cycle against N'max |z'[k]| "
      "|V^T tau_sec[k-1]| (not against maxima "
      "of the run). r_sec is checked against the value the hand pair alone gives, |tau|^2 - sum "
      "a_k (2 - a_k) (v_k^T tau)^2, in every cycle: "
      "it is 1 exactly where the activation is 0 and dips only through that pair. The paper's 60 "
      "Nm/s is reported as a claim with its verdict "
      "and the measured reasons (the impedance's own rate, the rate while nothing is active, other "
      "filters, joints 1-3 only).";
  if (!out.dir.empty()) {
    Table t;
    t.columns = {"t", "d_hh", "F_hh", "a_hh", "err", "r_sec", "tau_sec_norm", "tau_proj_norm"};
    for (const char* c : {"tau_sec_", "tau_proj_", "rate_", "tau_cmd_"})
      for (int j = 1; j <= 7; ++j) t.columns.push_back(c + std::to_string(j));
    for (std::size_t k = 0; k < d.t.size(); ++k) {
      std::vector<double> row{d.t[k],   d.d_hh[k],  d.F_hh[k],         d.a_hh[k],
                              d.err[k], d.r_sec[k], d.tau_sec_norm[k], d.tau_proj_norm[k]};
      for (const auto* v :
           {&d.tau_sec_arm[k], &d.tau_proj_arm[k], &d.tau_rate_arm[k], &d.tau_cmd_arm[k]})
        for (int j = 0; j < 7; ++j) row.push_back((*v)[j]);
      t.add(row);
    }
    writeTable(out, "exp2.csv", t, r);
    auto seven = [](int first, const std::string& lab) {
      std::string s = "plot ";
      for (int j = 0; j < 7; ++j)
        s += std::string(j ? ", " : "") + "'exp2.csv' u 1:" + std::to_string(first + j) +
             " w l t '" + lab + std::to_string(j + 1) + "'";
      return s + "\n";
    };
    std::string g = gnuplotHeader(1200, 800);
    g += "set output 'exp2_fig13.png'\nset multiplot layout 2,2 title 'Exp. #2 (Fig. 13)'\n"
         "set ylabel 'F_{rep} hand-hand [N]'\nplot 'exp2.csv' u 1:3 w l lw 2 t 'F_{rep}'\n"
         "set ylabel 'activation a_{hh}'\nset yrange [-0.05:1.05]\nplot 'exp2.csv' u 1:4 w l lw 2 "
         "t 'a = 1 - N_{des}(d)'\nset autoscale y\n"
         "set ylabel '[m]'\nplot 'exp2.csv' u 1:2 w l lw 2 t 'd hand-hand', '' u 1:5 w l lw 2 t "
         "'|x_d - x| right TCP', 0.10 dt 2 t 'd0', 0.05 dt 3 t 'z1', 0.13 dt 3 t 'z2'\n"
         "set ylabel '{/Symbol t}_{cmd} right arm [Nm]'\n" +
         seven(30, "j") + "unset multiplot\n";
    g += "set output 'exp2_fig14.png'\nset multiplot layout 4,1 title 'Exp. #2 (Fig. 14)'\n"
         "set ylabel '{/Symbol t}_{sec} [Nm]'\n" +
         seven(9, "j") + "set ylabel '{/Symbol t}_{sec,proj} [Nm]'\n" + seven(16, "j") +
         "set ylabel 'd/dt LP_{20Hz} [Nm/s]'\n" + seven(23, "j") +
         "set ylabel 'r_{sec}'\nset yrange [0:1.1]\nplot 'exp2.csv' u 1:6 w l lw 2 t "
         "'r_{sec}'\nunset multiplot\n";
    plot(out, "exp2", g, {"exp2_fig13.png", "exp2_fig14.png"}, r);
  }
  return r;
}

Check exp2ActivationSlopeCheck(const Exp2Data& d) {
  // |a[k] - a[k-1]| <= N'max |z[k] - z[k-1]| (mean value theorem on the cubic shaping) in every
  // cycle. z is the distance the law used; in a cycle where the pair was beyond the law's reach
  // (not used, a = 0), the independent hand-hand distance stands in for it, so entering the
  // pair set is checked too (it enters at d <= max(d0, z2), one cycle after a = 0).
  auto z = [&](std::size_t k) { return std::isfinite(d.z_law[k]) ? d.z_law[k] : d.d_hh[k]; };
  long cycles = 0, violations = 0;
  double worst = 0;
  for (std::size_t k = 1; k < d.a_hh.size(); ++k) {
    const double da = std::abs(d.a_hh[k] - d.a_hh[k - 1]);
    const double allowed = d.N_prime_max * std::abs(z(k) - z(k - 1));
    if (!std::isfinite(d.z_law[k]) && !std::isfinite(d.z_law[k - 1]) && da == 0.0)
      continue;  // not in range
    ++cycles;
    if (da > allowed * (1 + 1e-9) + 1e-12) ++violations;
    worst = std::max(worst, da - allowed);
  }
  return {"the activation's slope: |a[k] - a[k-1]| <= N'max |z[k] - z[k-1]| in every cycle",
          cycles > 0 && violations == 0,
          fmt(static_cast<double>(violations), 6) + " violations in " +
              fmt(static_cast<double>(cycles), 6) + " cycles, worst excess " + fmt(worst, 3)};
}

Check exp2ShapingTermCheck(const Exp2Data& d) {
  long cycles = 0, moving = 0, violations = 0;
  double worst_ratio = 0;
  for (std::size_t k = 0; k < d.shaping_term.size(); ++k) {
    if (!std::isfinite(d.shaping_term[k])) continue;
    ++cycles;
    if (d.shaping_term[k] > 0) ++moving;
    if (d.shaping_term[k] > d.shaping_bound[k] * (1 + 1e-9) + 1e-9) ++violations;
    if (d.shaping_bound[k] > 0)
      worst_ratio = std::max(worst_ratio, d.shaping_term[k] / d.shaping_bound[k]);
  }
  return {"Eq. (39) in every cycle: |sum da_k v_k v_k^T tau_sec| / h <= N'max |z'| |V^T tau_sec|",
          moving > 0 && violations == 0,
          fmt(static_cast<double>(violations), 6) + " violations in " +
              fmt(static_cast<double>(cycles), 6) + " cycles (" +
              fmt(static_cast<double>(moving), 6) +
              " with the activation changing), max term/bound " + fmt(worst_ratio, 4)};
}

Check exp2RsecCheck(const Exp2Data& d) {
  long cycles = 0, violations = 0, dips = 0;
  double worst = 0;
  for (std::size_t k = 0; k < d.r_sec.size(); ++k) {
    if (!std::isfinite(d.r_sec_expected[k])) continue;
    ++cycles;
    const double e = std::abs(d.r_sec[k] - d.r_sec_expected[k]);
    worst = std::max(worst, e);
    if (!(e <= 1e-9)) ++violations;
    if (d.r_sec[k] < 0.95) ++dips;
  }
  return {
      "r_sec = |N_hh tau_sec| / |tau_sec| of the hand pair alone (1e-9) in every cycle, and it "
      "dips below 0.95",
      cycles > 0 && violations == 0 && dips > 0,
      fmt(static_cast<double>(violations), 6) + " violations in " +
          fmt(static_cast<double>(cycles), 6) + " cycles, max |r_sec - expected| " + fmt(worst, 3) +
          ", " + fmt(static_cast<double>(dips), 6) + " cycles below 0.95, min " +
          fmt(d.min_r_sec, 3)};
}

Exp2Data computeExp2Slow(const RunMode& mode) {
  Exp2Params p;
  p.mode = mode;
  if (!p.mode.log_dir.empty()) p.mode.log_dir += "/slow";
  p.scene = experimentConfig("exp2_slow_scene.yaml");
  p.duration = 8.0;
  return computeExp2(p);
}

Check exp2PaperTorqueRateCheck(const Exp2Data& slow) {
  constexpr double kPaper = 60.0;  // Fig. 14: "peak values lower than 60Nm/s"
  return {"the paper's Fig. 14 at peak 0.40 m/s: max |d/dt LP20(tau_sec,proj)| < 60 Nm/s",
          slow.run.cycles_seen > 0 && slow.peak_torque_rate < kPaper,
          fmt(slow.peak_torque_rate, 3) + " Nm/s at joint " +
              std::to_string(slow.peak_torque_rate_joint) +
              ", t = " + fmt(slow.peak_torque_rate_t, 3) + " s (the impedance's own rate " +
              fmt(slow.peak_torque_rate_sec, 3) + " Nm/s)"};
}

std::vector<Claim> exp2Claims(const Exp2Data& d, const Exp2Data& slow) {
  std::vector<Claim> c;
  const bool no_collision = d.min_hand_distance > 0 && d.min_any_distance > 0;
  c.push_back({"the right hand is repelled from the left one, no collision (Fig. 13, 15)",
               "min hand-hand " + fmt(d.min_hand_distance, 3) + " m, min pair " +
                   fmt(d.min_any_distance, 3) + " m, max activation " + fmt(d.max_activation, 3),
               no_collision ? ClaimStatus::Reproduced : ClaimStatus::NotReproduced, ""});
  // Fig. 14: peaks below 60 Nm/s, mainly in the first arm joints.
  const double paper = 60.0;
  Claim rate{
      "peak |d/dt tau_sec,proj| < 60 Nm/s, mainly in the first arm joints (Fig. 14, 20 Hz "
      "low-pass)",
      fmt(d.peak_torque_rate, 3) + " Nm/s at joint " + std::to_string(d.peak_torque_rate_joint) +
          ", t = " + fmt(d.peak_torque_rate_t, 3) +
          " s (joints 1-3: " + fmt(d.peak_torque_rate_j123, 3) + " Nm/s)",
      ClaimStatus::Reproduced, ""};
  if (d.peak_torque_rate >= paper) {
    const bool slow_ok = exp2PaperTorqueRateCheck(slow).passed;
    rate.status = slow_ok ? ClaimStatus::Approximated : ClaimStatus::NotReproduced;
    rate.measured += "; the same path at peak 0.40 m/s: " + fmt(slow.peak_torque_rate, 3) + " Nm/s";
    rate.why =
        "at peak 0.60 m/s the Cartesian impedance's own rate, before any projection, already peaks "
        "at " +
        fmt(d.peak_torque_rate_sec, 3) + " Nm/s (joint 2 " + fmt(d.peak_rate_sec_joint[1], 3) +
        " Nm/s): the rate comes from the commanded motion (K_t = 500 N/m; the paper gives neither "
        "path nor speed), "
        "not from the shaping, whose term stays within Eq. (39) in every cycle. The filter is not "
        "the cause: a "
        "2nd-order Butterworth 20 Hz gives " +
        fmt(d.peak_torque_rate_bw2, 3) + " Nm/s, 1st order 10 Hz " +
        fmt(d.peak_torque_rate_lp10, 3) +
        " Nm/s; nor the choice of joints: joints 1-3 alone peak at " +
        fmt(d.peak_torque_rate_j123, 3) +
        " Nm/s; nor sampling (1 kHz, as the paper). At peak 0.40 m/s the impedance's "
        "own rate is " +
        fmt(slow.peak_torque_rate_sec, 3) + " Nm/s and the projected one " +
        fmt(slow.peak_torque_rate, 3) + " Nm/s" +
        (slow_ok ? " < 60 Nm/s (asserted)" : ", still >= 60 Nm/s");
  }
  c.push_back(rate);
  const Check rsec = exp2RsecCheck(d);
  c.push_back(
      {"r_sec dips while the hand pair is active; the impedance passes unaffected in the other "
       "directions (Fig. 14 bottom)",
       "min r_sec " + fmt(d.min_r_sec, 3) + " at t = " + fmt(d.min_r_sec_t, 3) + " s; " +
           rsec.detail,
       rsec.passed ? ClaimStatus::Reproduced : ClaimStatus::NotReproduced, ""});
  const Check slope = exp2ActivationSlopeCheck(d), term = exp2ShapingTermCheck(d);
  c.push_back(
      {"no discontinuities during the transition (Fig. 13 right/bottom); the projection's torque "
       "rate is bounded (39)",
       slope.detail + "; " + term.detail,
       slope.passed && term.passed ? ClaimStatus::Reproduced : ClaimStatus::NotReproduced, ""});
  c.push_back(
      {"a tracking error that follows the penetration of the hand field; small steady-state error "
       "(PD, Fig. 13 left)",
       "max |x_d - x| " + fmt(d.max_tracking_error, 3) + " m at t = " +
           fmt(d.max_tracking_error_t, 3) + " s, final " + fmt(d.final_tracking_error, 2) + " m",
       ClaimStatus::Approximated,
       "the shape is the paper's; its numbers cannot be compared: the path, its speed and the "
       "braked left arm differ "
       "(posture task instead of brakes)"});
  return c;
}

// ============================================================================ Experiment #3

Exp3Data computeExp3(const Exp3Params& prm) {
  Exp3Data d;
  d.params = prm;
  RunSpec spec;
  spec.scene = prm.scene.empty() ? experimentConfig("exp3_scene.yaml") : prm.scene;
  spec.controller = prm.controller.empty() ? experimentConfig("exp3.yaml") : prm.controller;
  spec.duration = prm.duration;
  spec.robot =
      experimentConfig("justin19_exp3.collision.yaml");  // reports up to z2 = 0.18 m + margin
  const controller::Config cfg = controller::loadConfigFile(spec.controller);
  d.N_prime_max = controller::maxSlope(cfg.shaping);
  const collision::RobotSetup setup = collision::loadRobot(spec.robot);
  const model::Model& m = setup.model;
  const int tcp = m.linkIndex("right_tcp"), ra = rightArmFirst(m);
  // cpp 1..3 as in the paper's text (and in collision.project).
  const std::pair<std::string, std::string> names[3] = {{"right_hand", "left_hand"},
                                                        {"right_arm_link_7", "left_hand"},
                                                        {"right_hand", "left_arm_link_7"}};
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
    if (std::isfinite(c.controller->minDistance()))
      d.min_any_distance = std::min(d.min_any_distance, c.controller->minDistance());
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
        if (dd > 0)
          d.max_step_ratio[i] = std::max(d.max_step_ratio[i], da / dd);
        else if (da > 0)
          d.max_step_ratio[i] = std::numeric_limits<double>::infinity();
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
    const double e =
        (c.controller->target().p - model::linkPlacement(m, law.model_data, tcp).p).norm();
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
  r.title =
      "Exp. #3 (Sec. VI, Table III #3, Figs. 16, 17): the right TCP commanded into the left hand, "
      "three pairs as three priority levels";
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
    r.metric(k + ".min_distance", d.min_pair_distance[i], "m",
             i == 0 ? "the only pair inside d0 = 0.10 m (Fig. 17)" : "stays outside d0 (Fig. 17)");
    r.metric(k + ".max_activation", d.max_activation[i], "",
             "partial, none complete (Fig. 17 top)");
    r.metric(k + ".max_activation_step", d.max_activation_step[i], "", "<= N'max |d'|max dt");
    r.metric(k + ".activation_step_bound", d.activation_step_bound[i], "");
    continuous = continuous && d.max_step_ratio[i] <= d.N_prime_max * (1 + 1e-9) &&
                 d.max_activation_step[i] <= d.activation_step_bound[i] * (1 + 1e-9);
    entered = entered && d.max_activation[i] > 0;
    steps += (i ? "; " : "") + k + " " + fmt(d.max_activation_step[i], 3) +
             " <= " + fmt(d.activation_step_bound[i], 3) + " (|da|/|dd| max " +
             fmt(d.max_step_ratio[i], 4) + " <= " + fmt(d.N_prime_max, 3) + ")";
  }
  r.metric("steady_error", d.steady_error, "m",
           "significant, not zero (Fig. 17 bottom, 1.5 s < t < 3 s)");
  r.metric("final_error", d.final_error, "m", "back at the start pose");
  r.metric("min_r_sec_hold", d.min_r_sec_hold, "",
           "most of tau_sec filtered after t = 1 s (Fig. 17)");
  r.metric("tau_sec_norm_hold", d.tau_sec_hold, "Nm");
  r.metric("tau_sec_proj_norm_hold", d.tau_proj_hold, "Nm");
  r.metric("N_prime_max", d.N_prime_max, "1/m", "9.4 (Table III)");
  r.metric("overflow_cycles", static_cast<double>(d.overflow_cycles), "",
           "cycles with more pairs in range than n_p (the law shifts the distances)");
  r.check(
      "no collision: every pair > 0" + std::string(mode.services ? "" : ", no MuJoCo contact"),
      d.min_any_distance > 0 && d.min_hand_distance > 0 && d.mujoco_contacts == 0,
      "min pair " + fmt(d.min_any_distance) + " m, hand-hand " + fmt(d.min_hand_distance) + " m");
  r.check(
      "the impedance yields: steady error > 1 cm and > 3x the free error at the end, < the "
      "commanded 0.25 m",
      d.steady_error > 0.01 && d.steady_error > 3 * d.final_error && d.steady_error < 0.25,
      "mean |x_d - x| over 1.5-3 s " + fmt(d.steady_error) + " m, at the end " +
          fmt(d.final_error) + " m");
  r.check("every level activates (a > 0)", entered,
          "max a " + fmt(d.max_activation[0], 3) + ", " + fmt(d.max_activation[1], 3) + ", " +
              fmt(d.max_activation[2], 3));
  r.check("activations continuous: |da| <= N'max |dd| each cycle", continuous, steps);
  r.check("priority order cpp 1, 2, 3 (priority: project) in every cycle", d.order_violations == 0,
          fmt(static_cast<double>(d.order_violations), 3) + " violations, " +
              fmt(static_cast<double>(d.cycles_with_all_three), 6) + " cycles with all three");
  r.discussion =
      "Table III #3, `priority: project` with the project list cpp 1 right hand - left hand, cpp 2 "
      "right wrist - left hand, cpp 3 right hand - "
      "left wrist (the paper's text; Fig. 17's caption swaps 2 and 3). The right TCP is commanded "
      "0.25 m into the left hand within 1.5 s, "
      "held until 3 s, then back in 1.5 s; the other joints are held by the posture task (no "
      "brakes in the sim_bridge). Continuity: with "
      "the cubic shaping, |a[k] - a[k-1]| <= N'max |d[k] - d[k-1]| by the mean value theorem, so a "
      "one-cycle step is bounded by N'max |d'|max dt.";
  if (!out.dir.empty()) {
    Table t;
    t.columns = {"t",
                 "a1",
                 "a2",
                 "a3",
                 "d1",
                 "d2",
                 "d3",
                 "tau_sec_norm",
                 "tau_proj_norm",
                 "tau_cmd_norm",
                 "err",
                 "r_sec"};
    for (std::size_t k = 0; k < d.t.size(); ++k)
      t.add({d.t[k], d.a[0][k], d.a[1][k], d.a[2][k], d.d[0][k], d.d[1][k], d.d[2][k],
             d.tau_sec_norm[k], d.tau_proj_norm[k], d.tau_cmd_norm[k], d.err[k], d.r_sec[k]});
    writeTable(out, "exp3.csv", t, r);
    std::string g = gnuplotHeader(1000, 1000);
    g += "set output 'exp3_fig17.png'\nset multiplot layout 4,1 title 'Exp. #3 (Fig. 17)'\n"
         "set ylabel 'activation'\nset yrange [-0.05:1.05]\nplot 'exp3.csv' u 1:2 w l lw 2 t 'cpp1 "
         "rhand-lhand', '' u 1:3 w l lw 2 t 'cpp2 rwrist-lhand', '' u 1:4 w l lw 2 t 'cpp3 "
         "rhand-lwrist'\nset autoscale y\n"
         "set ylabel 'd [m]'\nplot 'exp3.csv' u 1:5 w l lw 2 t 'cpp1', '' u 1:6 w l lw 2 t 'cpp2', "
         "'' u 1:7 w l lw 2 t 'cpp3', 0.10 dt 2 t 'd0', 0.02 dt 3 t 'z1', 0.18 dt 3 t 'z2'\n"
         "set ylabel '[Nm]'\nplot 'exp3.csv' u 1:8 w l lw 2 t '|{/Symbol t}_{sec}|', '' u 1:9 w l "
         "lw 2 t '|{/Symbol t}_{sec,proj}|', '' u 1:10 w l t '|{/Symbol t}_{cmd}| right arm'\n"
         "set ylabel '|x_d - x| [m]'\nplot 'exp3.csv' u 1:11 w l lw 2 t 'right TCP error'\nunset "
         "multiplot\n";
    plot(out, "exp3", g, {"exp3_fig17.png"}, r);
  }
  return r;
}

}  // namespace tauguard::experiments

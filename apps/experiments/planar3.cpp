#include "apps/experiments/planar3.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "controller/classical_projection.hpp"
#include "controller/null_space_projector.hpp"
#include "controller/transition_shaping.hpp"
#include "services/common/paths.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard::experiments {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

/// The 2-D TCP task: position, Jacobian rows x, y, manipulability.
struct Tcp {
  Vec2 x;
  Eigen::Matrix<double, 2, 3> J;
  double m = 0;
};

class Arm {
 public:
  explicit Arm(const std::string& urdf)
      : model_(model::loadUrdfFile(urdf)), data_(model_), J6_(6, model_.nv) {
    tcp_ = model_.linkIndex("tcp");
    if (model_.nv != 3 || tcp_ < 0)
      throw std::runtime_error(urdf + ": planar3 needs 3 movable joints and a 'tcp' link");
  }
  const model::Model& model() const { return model_; }

  Tcp tcp(const Vec3& q) {
    model::forwardKinematics(model_, data_, q);
    Tcp t;
    t.x = model::linkPlacement(model_, data_, tcp_).p.head<2>();
    model::linkJacobian(model_, data_, tcp_, J6_);
    t.J = J6_.topRows<2>();
    t.m = std::sqrt(std::max(0.0, (t.J * t.J.transpose()).determinant()));
    return t;
  }
  /// grad m_kin by central differences (h = 1e-7 rad; q is a plain vector space here).
  Vec3 gradM(const Vec3& q) {
    Vec3 g;
    const double h = 1e-7;
    for (int k = 0; k < 3; ++k) {
      Vec3 qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      g[k] = (tcp(qp).m - tcp(qm).m) / (2 * h);
    }
    return g;
  }
  /// Plant: qdd = M^-1 (tau - c - b qd).
  Vec3 accel(const Vec3& q, const Vec3& qd, const Vec3& tau, double b) {
    model::computeAll(model_, data_, q, qd);
    return data_.M.llt().solve(tau - data_.c - b * qd);
  }

 private:
  model::Model model_;
  model::Data data_;
  model::Matrix6X J6_;
  int tcp_ = -1;
};

Planar3Run simulate(const Planar3Params& p, bool classical,
                    const controller::TransitionShaping& shaping) {
  Arm arm(p.urdf.empty() ? configDir() + "/experiments/planar3.urdf" : p.urdf);
  Planar3Run r;
  r.classical = classical;
  Vec3 q = p.q0, qd = Vec3::Zero();
  const Vec2 x0 = arm.tcp(q).x;
  const double reach = 0.5 + 0.4 + 0.3;
  const Vec2 goal = p.goal_reach * reach * Vec2(std::cos(p.goal_angle), std::sin(p.goal_angle));
  const controller::RankShaping rank{1e-9,
                                     1e-8};  // |grad m| stays ~0.5 m: the rank shaping never acts
  Eigen::MatrixXd V(3, 2);
  const long steps = std::lround(p.duration / p.period);
  double prev_a = 0, prev_z = 0;
  Vec3 prev_cmd = Vec3::Zero(), prev_proj = Vec3::Zero();
  double max_zdot = 0, max_along = 0;
  r.min_z = 1e9;
  for (long k = 0; k <= steps; ++k) {
    const double t = k * p.period;
    // Reference: cubic time scaling from the initial TCP to the goal.
    const double s = std::clamp((t - p.t_start) / p.t_move, 0.0, 1.0);
    const double sig = 3 * s * s - 2 * s * s * s;
    const double dsig =
        (t > p.t_start && t < p.t_start + p.t_move) ? (6 * s - 6 * s * s) / p.t_move : 0.0;
    const Vec2 x_d = x0 + sig * (goal - x0), xd_d = dsig * (goal - x0);
    // Controller.
    const Tcp c = arm.tcp(q);
    const Vec2 xd = c.J * qd;
    const Vec3 tau_sec = c.J.transpose() * (p.K * (x_d - c.x) + p.D * (xd_d - xd));
    const Vec3 grad = arm.gradM(q);
    const double z = c.m;
    const Vec3 tau_prim = z <= p.m0 ? Vec3(2 * p.k_s * (p.m0 - z) * grad) : Vec3::Zero();
    controller::ProjectorDirections dirs;
    double a = 0;
    if (!classical) {
      a = controller::activation(shaping, z);                                 // Eq. (34)
      controller::pairProjectorRelative(grad.transpose(), a, rank, V, dirs);  // Eq. (41)
    } else {
      controller::pairProjectorRelative(grad.transpose(), 1.0, rank, V, dirs);
      // (31) on J = tau_prim^T = [2 k_s (m0 - m)]_+ grad^T: sigma = scale * |grad|.
      controller::classicalActivation(z <= p.m0 ? 2 * p.k_s * (p.m0 - z) : 0.0, p.classical_eps,
                                      dirs);
      a = dirs.count > 0 ? dirs.a[0] : 0.0;
    }
    Eigen::VectorXd proj = tau_sec;
    controller::applyProjector(V, dirs, proj);
    const Vec3 tau_proj = proj;
    const Vec3 tau_cmd = tau_prim + tau_proj;
    const Vec3 v = grad.normalized();
    // Record.
    r.t.push_back(t);
    r.z.push_back(z);
    r.a.push_back(a);
    r.q.push_back(q);
    r.x.push_back(c.x);
    r.x_d.push_back(x_d);
    r.tau_sec.push_back(tau_sec);
    r.tau_proj.push_back(tau_proj);
    r.tau_prim.push_back(tau_prim);
    r.tau_cmd.push_back(tau_cmd);
    r.tau_prim_norm.push_back(tau_prim.norm());
    r.along_sec.push_back(v.dot(tau_sec));
    r.along_proj.push_back(v.dot(tau_proj));
    r.min_z = std::min(r.min_z, z);
    if (k > 0) {
      const double step = (tau_cmd - prev_cmd).cwiseAbs().maxCoeff();
      if (step > r.max_cmd_step) {
        r.max_cmd_step = step;
        r.max_cmd_step_t = t;
      }
      r.max_proj_rate =
          std::max(r.max_proj_rate, (tau_proj - prev_proj).cwiseAbs().maxCoeff() / p.period);
      const bool sw = classical ? (a != prev_a)
                                : ((prev_a == 0.0) != (a == 0.0) || (prev_a == 1.0) != (a == 1.0));
      if (sw) {
        ++r.switches;
        r.switch_times.push_back(t);
        r.min_switch_step = r.switches == 1 ? step : std::min(r.min_switch_step, step);
      }
      if (prev_a == 0.0 && a > 0.0) ++r.entries;
      const double dz = std::abs(z - prev_z);
      if (dz > 1e-12) r.max_slope_ratio = std::max(r.max_slope_ratio, std::abs(a - prev_a) / dz);
      max_zdot = std::max(max_zdot, dz / p.period);
      r.max_shaping_rate =
          std::max(r.max_shaping_rate, std::abs(a - prev_a) / p.period * std::abs(v.dot(tau_sec)));
    }
    max_along = std::max(max_along, std::abs(v.dot(tau_sec)));
    if (a == 1.0) {
      ++r.full_steps;
      r.max_along_proj_full = std::max(r.max_along_proj_full, std::abs(v.dot(tau_proj)));
      r.max_along_sec_full = std::max(r.max_along_sec_full, std::abs(v.dot(tau_sec)));
    }
    prev_a = a;
    prev_z = z;
    prev_cmd = tau_cmd;
    prev_proj = tau_proj;
    if (k == steps) break;
    // Plant: RK4 over one period, command held (zero-order hold).
    const double h = p.period;
    const Vec3 k1v = arm.accel(q, qd, tau_cmd, p.friction), k1q = qd;
    const Vec3 k2v = arm.accel(q + 0.5 * h * k1q, qd + 0.5 * h * k1v, tau_cmd, p.friction),
               k2q = qd + 0.5 * h * k1v;
    const Vec3 k3v = arm.accel(q + 0.5 * h * k2q, qd + 0.5 * h * k2v, tau_cmd, p.friction),
               k3q = qd + 0.5 * h * k2v;
    const Vec3 k4v = arm.accel(q + h * k3q, qd + h * k3v, tau_cmd, p.friction), k4q = qd + h * k3v;
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  r.final_z = r.z.back();
  // Jumps: each switch's step against its neighbourhood (a discontinuity stands out; a
  // switch where the lower level has almost no torque along v cannot show one).
  r.min_jump_ratio = 1e9;
  for (const double ts : r.switch_times) {
    const std::size_t k = static_cast<std::size_t>(std::lround(ts / p.period));
    if (std::abs(r.along_sec[k]) < 0.1) continue;
    ++r.jump_events;
    const double st = (r.tau_cmd[k] - r.tau_cmd[k - 1]).cwiseAbs().maxCoeff();
    double nb = 1e-12;
    for (std::size_t j = k >= 11 ? k - 10 : 1; j <= k + 10 && j < r.t.size(); ++j)
      if (j != k) nb = std::max(nb, (r.tau_cmd[j] - r.tau_cmd[j - 1]).cwiseAbs().maxCoeff());
    r.min_jump_ratio = std::min(r.min_jump_ratio, st / nb);
  }
  if (r.jump_events == 0) r.min_jump_ratio = 0;
  r.shaping_rate_bound =
      shaping.z2 > shaping.z1 ? controller::maxSlope(shaping) * max_zdot * max_along : 0.0;
  return r;
}

}  // namespace

Planar3Data computePlanar3(const Planar3Params& p) {
  Planar3Data d;
  d.params = p;
  const controller::TransitionShaping shaping = controller::shapingFromMaxSlope(
      controller::TransitionShape::Cubic, p.m0 - 1.5 / p.N_prime_max, p.N_prime_max);
  d.z1 = shaping.z1;
  d.z2 = shaping.z2;
  d.shaped = simulate(p, false, shaping);
  d.classical = simulate(p, true, shaping);
  return d;
}

Check planar3SlopeCheck(const Planar3Run& s, double N_prime_max) {
  // Per sample, not from the run's maxima: |a[k] - a[k-1]| <= N'max |z[k] - z[k-1]|, also where
  // z hardly moves (then a must not move either).
  long violations = 0;
  double worst = 0;
  for (std::size_t k = 1; k < s.a.size(); ++k) {
    const double da = std::abs(s.a[k] - s.a[k - 1]),
                 allowed = N_prime_max * std::abs(s.z[k] - s.z[k - 1]);
    if (da > allowed * (1 + 1e-9) + 1e-12) ++violations;
    worst = std::max(worst, da - allowed);
  }
  return {"shaped activation within N'max: |da| <= N'max |dz| at every sample",
          s.a.size() > 1 && violations == 0,
          std::to_string(violations) + " violations in " + std::to_string(s.a.size()) +
              " samples, worst excess " + fmt(worst, 3) + "; max |da|/|dz| " +
              fmt(s.max_slope_ratio, 6) + " <= " + fmt(N_prime_max, 3) +
              "; projector torque rate " + fmt(s.max_shaping_rate, 4) +
              " Nm/s (the (39) bound from the run's maxima " + fmt(s.shaping_rate_bound, 4) +
              " Nm/s, information)"};
}

ExperimentResult runPlanar3(const OutputOptions& out) {
  ExperimentResult r;
  r.name = "planar3";
  r.title =
      "Sec. III-G, Figs. 10-12: planar 3-link arm, singularity avoidance (N'max = 30) over a 2-D "
      "Cartesian impedance";
  r.mode = "pure";
  const Planar3Data d = computePlanar3();
  const Planar3Run& s = d.shaped;
  const Planar3Run& c = d.classical;
  const double Np = d.params.N_prime_max;
  r.metric("z1", d.z1, "m^2", "z1 = z2 - 1.5/N'max");
  r.metric("z2_m0", d.z2, "m^2", "z2 = m0");
  r.metric("shaped.transition_entries", s.entries, "",
           "several penetrations of the transition area (Fig. 10)");
  r.metric("shaped.full_activation_time", s.full_steps * d.params.period, "s",
           "shaded interval of Fig. 11");
  r.metric("shaped.final_z", s.final_z, "m^2", "steady state a little below z2 (Fig. 10)");
  r.metric("shaped.min_z", s.min_z, "m^2");
  r.metric("shaped.max_cmd_step", s.max_cmd_step, "Nm", "continuous (Fig. 12 top)");
  r.metric("classical.max_cmd_step", c.max_cmd_step, "Nm",
           "jumps at 1.8, 3.6, 5.4 s (Fig. 12 bottom)");
  r.metric("step_ratio_classical_over_shaped", c.max_cmd_step / s.max_cmd_step, "",
           ">= 10 (issue 6)");
  r.metric("classical.switches", c.switches, "", "3 in the paper's run");
  r.metric("classical.min_jump_ratio", c.min_jump_ratio, "",
           "step at a switch / largest neighbouring step");
  r.metric("shaped.max_dA_dz", s.max_slope_ratio, "1/m^2", "<= N'max = 30");
  r.metric("shaped.max_projector_torque_rate", s.max_shaping_rate, "Nm/s", "<= (39) bound");
  r.metric("shaped.projector_torque_rate_bound", s.shaping_rate_bound, "Nm/s",
           "N'max max|dz/dt| max|v^T tau_sec|");
  r.metric("shaped.max_along_proj_at_full", s.max_along_proj_full, "Nm", "0 (Fig. 11)");
  r.metric("shaped.max_along_sec_at_full", s.max_along_sec_full, "Nm",
           "what would pass without the projector");
  r.check("classical jumps at every (de)activation", c.jump_events > 0 && c.min_jump_ratio >= 3.0,
          std::to_string(c.jump_events) + " of " + std::to_string(c.switches) +
              " switches with |v^T tau_sec| >= 0.1 Nm; each step >= " + fmt(c.min_jump_ratio, 3) +
              "x its neighbours");
  r.check("largest classical step >= 10x the shaped one", c.max_cmd_step >= 10.0 * s.max_cmd_step,
          fmt(c.max_cmd_step, 4) + " Nm vs " + fmt(s.max_cmd_step, 4) + " Nm");
  r.check(planar3SlopeCheck(s, Np));
  r.check("no lower-level torque along the primary direction at full activation (Fig. 11)",
          s.full_steps > 0 && s.max_along_proj_full <= 1e-12 * std::max(1.0, s.max_along_sec_full),
          std::to_string(s.full_steps) + " samples at a = 1, max |v^T tau_sec,proj| " +
              fmt(s.max_along_proj_full, 3) + " Nm (|v^T tau_sec| up to " +
              fmt(s.max_along_sec_full, 3) + " Nm)");
  r.check("transition crossed several times", s.entries >= 2,
          std::to_string(s.entries) + " entries into [z1, z2]");
  r.discussion =
      "The plant is config/experiments/planar3.urdf (links 0.5/0.4/0.3 m, 1 kg point-like masses "
      "at the distal joints: our reading "
      "of \"decoupled masses\"), with viscous joint friction b = 0.3 Nms/rad, RK4 at 1 kHz with "
      "the command held over each period. "
      "The reference moves the TCP in 1 s to the fully stretched arm (the singular configuration) "
      "and holds it there; K = 100 N/m, "
      "D = 1 Ns/m (about 5 % of critical). m0 = z2 = 0.12 m², N'max = 30 gives z1 = 0.07 m², k_s = "
      "25. The paper gives none of these "
      "numbers; they were chosen so that, as in Fig. 10, the transition is entered several times, "
      "fully activated at least once, "
      "and the steady state ends a little below z2. The classical run uses the same law with the "
      "hard threshold (31) on "
      "J = τ_primᵀ (ε = 1e-3 Nm): each switch moves the command by |vᵀτ_sec| in one sample. In the "
      "paper the classical run switches "
      "at 1.8, 3.6 and 5.4 s; here its trajectory departs from the shaped one after the first "
      "switch and it switches " +
      std::to_string(c.switches) +
      " times. A switch at which the lower level has (almost) no torque along v cannot show a "
      "jump; "
      "those (|vᵀτ_sec| < 0.1 Nm) are left out of the jump check.";
  if (!out.dir.empty()) {
    Table t;
    t.columns = {"t",          "z",         "a",         "N",         "tau_prim_1", "tau_prim_2",
                 "tau_prim_3", "tau_sec_1", "tau_sec_2", "tau_sec_3", "tau_proj_1", "tau_proj_2",
                 "tau_proj_3", "tau_cmd_1", "tau_cmd_2", "tau_cmd_3", "along_sec",  "along_proj",
                 "full",       "c_z",       "c_a",       "c_cmd_1",   "c_cmd_2",    "c_cmd_3",
                 "x",          "y",         "x_d",       "y_d"};
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      t.add({s.t[k],
             s.z[k],
             s.a[k],
             1 - s.a[k],
             s.tau_prim[k][0],
             s.tau_prim[k][1],
             s.tau_prim[k][2],
             s.tau_sec[k][0],
             s.tau_sec[k][1],
             s.tau_sec[k][2],
             s.tau_proj[k][0],
             s.tau_proj[k][1],
             s.tau_proj[k][2],
             s.tau_cmd[k][0],
             s.tau_cmd[k][1],
             s.tau_cmd[k][2],
             s.along_sec[k],
             s.along_proj[k],
             s.a[k] == 1.0 ? 1.0 : 0.0,
             c.z[k],
             c.a[k],
             c.tau_cmd[k][0],
             c.tau_cmd[k][1],
             c.tau_cmd[k][2],
             s.x[k][0],
             s.x[k][1],
             s.x_d[k][0],
             s.x_d[k][1]});
    }
    writeTable(out, "planar3.csv", t, r);
    const std::string z1 = fmt(d.z1, 6), z2 = fmt(d.z2, 6);
    std::string g = gnuplotHeader(1000, 1100);
    g += "set output 'planar3_fig10.png'\nset multiplot layout 4,1 title \"Fig. 10: activation of "
         "the singularity avoidance, N'_{max} = 30 (shaped)\"\n"
         "set ylabel 'z = m_{kin} [m^2]'\nplot 'planar3.csv' u 1:2 w l lw 2 t 'z', " +
         z1 + " dt 2 t 'z1', " + z2 +
         " dt 2 t 'z2 = m0'\n"
         "set ylabel 'N_{des}'\nset yrange [-0.05:1.05]\nplot 'planar3.csv' u 1:4 w l lw 2 t "
         "'N_{des}(t)'\nset autoscale y\n"
         "set ylabel '{/Symbol t}_{prim} [Nm]'\nplot 'planar3.csv' u 1:5 w l t 'joint 1', '' u 1:6 "
         "w l t 'joint 2', '' u 1:7 w l t 'joint 3'\n"
         "set ylabel '{/Symbol t}_{sec} [Nm]'\nset xlabel 't [s]'\nplot 'planar3.csv' u 1:8 w l lc "
         "1 t 'sec 1', '' u 1:9 w l lc 2 t 'sec 2', '' u 1:10 w l lc 3 t 'sec 3',"
         " '' u 1:11 w l dt 2 lc 1 t 'proj 1', '' u 1:12 w l dt 2 lc 2 t 'proj 2', '' u 1:13 w l "
         "dt 2 lc 7 t 'proj 3'\nunset multiplot\nunset xlabel\n";
    g += gnuplotHeader(1000, 500);
    g += "set output 'planar3_fig11.png'\nset title 'Fig. 11: lower-level torque along the primary "
         "direction, v^T {/Symbol t} (shaded: full activation)'\n"
         "set xlabel 't [s]'\nset ylabel '[Nm]'\nset style fill transparent solid 0.25 noborder\n"
         "plot 'planar3.csv' u 1:($19 > 0 ? 6 : NaN):($19 > 0 ? -6 : NaN) w filledcurves lc rgb "
         "'gray' t 'a = 1',"
         " '' u 1:17 w l t 'v^T {/Symbol t}_{sec}', '' u 1:18 w l lw 2 t 'v^T {/Symbol "
         "t}_{sec,proj}'\n";
    g += gnuplotHeader(1000, 800);
    g += "set output 'planar3_fig12.png'\nset multiplot layout 2,1 title 'Fig. 12: {/Symbol "
         "t}_{cmd} = {/Symbol t}_{prim} + N {/Symbol t}_{sec}'\n"
         "unset title\nset ylabel 'shaped [Nm]'\nplot 'planar3.csv' u 1:14 w l t 'joint 1', '' u "
         "1:15 w l t 'joint 2', '' u 1:16 w l t 'joint 3'\n"
         "set ylabel 'classical [Nm]'\nplot 'planar3.csv' u 1:22 w l t 'joint 1', '' u 1:23 w l t "
         "'joint 2', '' u 1:24 w l t 'joint 3'\nunset multiplot\n";
    plot(out, "planar3", g, {"planar3_fig10.png", "planar3_fig11.png", "planar3_fig12.png"}, r);
  }
  return r;
}

}  // namespace tauguard::experiments

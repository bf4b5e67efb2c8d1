#include "apps/experiments/humanoid.hpp"

#include <unistd.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "collision_server/distance_query.hpp"
#include "controller/scene.hpp"
#include "controller/transition_shaping.hpp"
#include "apps/launch/run_record.hpp"
#include "services/common/paths.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::experiments {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string expConfig(const std::string& f) {
  return configDir() + "/experiments/" + f;
}

/// The controller YAML with collision.zeta replaced (written next to the outputs or to a temp dir).
std::string exp1ConfigWithZeta(double zeta) {
  std::ifstream in(expConfig("exp1.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "  zeta: 0.0";
  const auto pos = text.find(key);
  if (pos == std::string::npos)
    throw std::runtime_error(expConfig("exp1.yaml") +
                             ": collision.zeta line '  zeta: 0.0' not found");
  text.replace(pos, key.size(), "  zeta: " + fmt(zeta, 6));
  const auto dir =
      std::filesystem::temp_directory_path() / ("tauguard_exp1_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / ("exp1_zeta_" + fmt(zeta, 3) + ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

// ============================================================================ Experiment #1

namespace {

/// The throw: q'_f = M_ff^-1 J_f^T u (an impulse u at the left hand's point closest to the right
/// hand, along the direction to it), or Exp1Params::throw_direction; scaled to the energy.
Eigen::VectorXd exp1Throw(const collision::RobotSetup& setup, const Eigen::VectorXd& q0,
                          const std::vector<int>& fj, const Exp1Params& prm) {
  const model::Model& m = setup.model;
  const auto nf = static_cast<Eigen::Index>(fj.size());
  model::Data kin(m);
  model::forwardKinematics(m, kin, q0);
  model::crba(m, kin);
  Eigen::MatrixXd Mff(nf, nf);
  for (Eigen::Index a = 0; a < nf; ++a)
    for (Eigen::Index b = 0; b < nf; ++b)
      Mff(a, b) = kin.M(fj[static_cast<std::size_t>(a)], fj[static_cast<std::size_t>(b)]);
  Eigen::VectorXd qa(nf);
  if (!prm.throw_direction.empty()) {
    if (static_cast<Eigen::Index>(prm.throw_direction.size()) != nf)
      throw std::invalid_argument("exp1: throw_direction needs one value per free joint");
    qa = Eigen::Map<const Eigen::VectorXd>(prm.throw_direction.data(), nf);
  } else {
    const auto& cm = setup.collision;
    const int lh = m.linkIndex("left_hand"), rh = m.linkIndex("right_hand");
    collision::CollisionData cd(m, cm);
    collision::computeDistances(m, cm, cd, q0);
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero();
    for (const auto& vp : cm.pairs) {
      const int la = cm.volumes[static_cast<std::size_t>(vp.a)].link,
                lb = cm.volumes[static_cast<std::size_t>(vp.b)].link;
      if (!((la == lh && lb == rh) || (la == rh && lb == lh))) continue;
      const auto res = collision::pairDistance(cm, cd, vp);
      if (res.distance >= best) continue;
      best = res.distance;
      p = la == lh ? res.x_a : res.x_b;
      u = la == lh ? res.normal
                   : Eigen::Vector3d(-res.normal);  // from the left hand toward the right hand
    }
    if (!std::isfinite(best))
      throw std::runtime_error("exp1: no checked volume pair between the hands");
    model::Matrix3X J(3, m.nv);
    model::pointJacobianWorld(m, kin, m.links[static_cast<std::size_t>(lh)].body, p, J);
    Eigen::VectorXd g(nf);
    for (Eigen::Index a = 0; a < nf; ++a) g[a] = J.col(fj[static_cast<std::size_t>(a)]).dot(u);
    qa = Mff.ldlt().solve(g);
  }
  qa *= std::sqrt(2 * prm.kinetic_energy / qa.dot(Mff * qa));
  Eigen::VectorXd dq0 = Eigen::VectorXd::Zero(m.nv);
  for (Eigen::Index a = 0; a < nf; ++a) dq0[fj[static_cast<std::size_t>(a)]] = qa[a];
  return dq0;
}

double lerp(double a, double b, double s) {
  return a + s * (b - a);
}

}  // namespace

RunSpec exp1Spec(const Exp1Params& prm, double zeta) {
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  const model::Model& m = setup.model;
  RunSpec spec;
  spec.scene = expConfig("exp1_scene.yaml");
  spec.controller = exp1ConfigWithZeta(zeta);
  spec.duration = prm.duration;
  spec.bridge_config = expConfig("exp1_bridge.yaml");
  const controller::Scene scene = controller::loadScene(spec.scene, m.nv);
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(scene.q0.data(), m.nv);
  std::vector<int> fj;
  for (int k = 0; k < m.nv; ++k) {
    const std::string& name = m.joints[static_cast<std::size_t>(k)].name;
    if (name.rfind("left_arm_joint_", 0) == 0)
      fj.push_back(k);
    else
      spec.locked_joints.push_back(name);
  }
  const Eigen::VectorXd dq0 = exp1Throw(setup, q0, fj, prm);
  spec.dq0.assign(dq0.data(), dq0.data() + dq0.size());
  return spec;
}

Exp1Data computeExp1(const Exp1Params& prm) {
  Exp1Data data;
  data.params = prm;
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  const model::Model& m = setup.model;
  const std::string scene_path = expConfig("exp1_scene.yaml");
  const controller::Scene scene = controller::loadScene(scene_path, m.nv);
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(scene.q0.data(), m.nv);
  double arm_mass = 0;
  for (int k = 0; k < m.nv; ++k)
    if (m.joints[static_cast<std::size_t>(k)].name.rfind("left_arm_joint_", 0) == 0)
      arm_mass += m.inertia[static_cast<std::size_t>(k)].mass;
  {
    const RunSpec base = exp1Spec(prm, prm.zetas.empty() ? 0.0 : prm.zetas.front());
    data.locked_joints = base.locked_joints;
    data.dq0 = base.dq0;
  }
  const int lh = m.linkIndex("left_hand"), rh = m.linkIndex("right_hand"),
            tcp = m.linkIndex("left_tcp");
  const double d0 = 0.15;
  for (const double zeta : prm.zetas) {
    RunSpec spec = exp1Spec(prm, zeta);
    spec.locked_joints = data.locked_joints;
    spec.dq0 = data.dq0;
    Exp1Run r;
    r.zeta = zeta;
    r.arm_mass = arm_mass;
    r.min_hand_distance = r.min_wrist_distance = r.min_any_distance = 1e9;
    r.mujoco_contacts = prm.mode.services ? -1 : 0;
    cli::LinkDistance dist_hh(setup, "left_hand", "right_hand"),
        dist_hw(setup, "left_hand", "right_arm_link_7");
    model::Matrix6X J(6, m.nv);
    bool inside = false, reached_min = false, first = true;
    double prev_d = kNaN, prev_t = 0, prev_T = 0, prev_vtcp = 0, prev_ddot = 0, E0 = 0, E = 0,
           E_out = 0;
    auto speed = [&](double T) { return std::sqrt(2 * std::max(T, 0.0) / arm_mass); };
    try {
      RunMode mode = prm.mode;
      if (!mode.log_dir.empty())
        mode.log_dir += "/zeta_" + fmt(zeta, 2);  // one set of processes per run
      r.run = runSystem(spec, mode, [&](const Cycle& c) {
        const Eigen::VectorXd& q = *c.q;
        const Eigen::VectorXd& qd = *c.qd;
        const auto& law = c.controller->law();
        const double t = c.t;
        const double T =
            0.5 * qd.dot(law.model_data.M *
                         qd);  // M(q) of this state (the law's model update); locked joints at rest
        model::linkJacobian(m, law.model_data, tcp, J);
        const double vtcp = (J.topRows(3) * qd).norm();
        const double dhh = dist_hh(q), dhw = dist_hw(q);
        const double h = first ? 0.001 : t - prev_t;  // > 1 ms only where the recorder lost a state
        const double ddot = std::isfinite(prev_d) ? (dhh - prev_d) / h : 0.0;
        r.min_wrist_distance = std::min(r.min_wrist_distance, dhw);
        const double md = c.controller->minDistance();
        if (std::isfinite(md)) r.min_any_distance = std::min(r.min_any_distance, md);
        if (c.mujoco_contacts > 0) ++r.mujoco_contacts;
        int active = 0;
        double V = 0, F = 0, Fd = 0, power = 0, pdamp = 0;
        for (int s = 0; s < law.n_pairs; ++s) {
          const auto& st = law.pairs[static_cast<std::size_t>(s)];
          active += st.distance < d0;
          V += st.field.V;
          const ContactPair& cp = c.report->pairs[static_cast<std::size_t>(st.input_index)];
          if ((cp.link_a == lh && cp.link_b == rh) || (cp.link_a == rh && cp.link_b == lh)) {
            F = st.field.F;
            const Eigen::Vector2d v(st.ddot_i, st.ddot_j);
            const Eigen::Vector2d fd = -st.D * v;
            Fd = fd[1];  // damping force on the j side along e
            pdamp = v.dot(fd);
            power = F * (st.ddot_j - st.ddot_i) + pdamp;  // Eq. (23): the pair's power on the arm
          }
        }
        r.max_active_pairs = std::max(r.max_active_pairs, active);
        r.overflow_cycles += law.overflow;
        E = T + V;
        if (first) {
          r.kinetic_energy0 = T;
          E0 = E;
        }
        if (!r.left) {  // the throw and the encounter (afterwards the arm swings on and may meet
                        // its joint limits)
          r.energy_drift = std::max(r.energy_drift, std::abs(E - E0));
          E_out = E;
        }
        if (!first && !r.entered && prev_d > d0 && dhh <= d0) {  // impact
          const double s = (prev_d - d0) / (prev_d - dhh);
          r.entered = inside = true;
          r.t_in = lerp(prev_t, t, s);
          r.impact_kinetic_energy = lerp(prev_T, T, s);
          r.impact_speed = speed(r.impact_kinetic_energy);
          r.impact_normal_speed = -ddot;
          r.impact_tcp_speed = lerp(prev_vtcp, vtcp, s);
        }
        if (dhh < r.min_hand_distance) {
          r.min_hand_distance = dhh;
          r.t_min = t;
        }
        if (inside && !reached_min && ddot >= 0 && prev_ddot < 0) reached_min = true;
        if (inside && !reached_min) r.absorbed_energy += -power * h;
        if (inside) r.dissipated_energy += -pdamp * h;
        if (inside && reached_min && !r.left)
          r.rebound_speed = std::max(r.rebound_speed, speed(T));  // until it leaves (below)
        if (inside && !first && prev_d <= d0 && dhh > d0) {       // rebound
          const double s = (d0 - prev_d) / (dhh - prev_d);
          r.left = true;
          inside = false;
          r.t_out = lerp(prev_t, t, s);
          r.rebound_kinetic_energy = lerp(prev_T, T, s);
          r.rebound_speed = speed(r.rebound_kinetic_energy);
          r.rebound_normal_speed = ddot;
          r.rebound_tcp_speed = lerp(prev_vtcp, vtcp, s);
        }
        r.t.push_back(t);
        r.d_hh.push_back(dhh);
        r.d_hw.push_back(dhw);
        r.ddot_hh.push_back(ddot);
        r.F_hh.push_back(F);
        r.Fd_hh.push_back(Fd);
        r.T.push_back(T);
        r.E.push_back(E);
        prev_d = dhh;
        prev_t = t;
        prev_T = T;
        prev_vtcp = vtcp;
        prev_ddot = ddot;
        first = false;
      });
    } catch (...) {
      std::filesystem::remove(spec.controller);
      throw;
    }
    std::error_code ec;
    std::filesystem::remove(spec.controller, ec);
    std::filesystem::remove(std::filesystem::path(spec.controller).parent_path(),
                            ec);  // the folder, once empty
    r.penetration = d0 - r.min_hand_distance;
    r.energy_loss = E0 - E_out;
    data.runs.push_back(std::move(r));
  }
  return data;
}

ExperimentResult runExp1(const OutputOptions& out, const RunMode& mode) {
  ExperimentResult r;
  r.name = "exp1";
  r.title =
      "Exp. #1 (Sec. II-D, Table I, Fig. 6): left arm thrown onto the right arm, zeta = 0, 0.7, "
      "1.0, 1.3";
  r.mode = mode.services ? "services" : "inproc";
  Exp1Params p;
  p.mode = mode;
  if (!out.dir.empty() && mode.services) p.mode.log_dir = out.dir + "/logs";
  const Exp1Data d = computeExp1(p);
  bool no_contact = true, shrinks = true, rebound_decreases = true, all_left = true;
  std::string pen, reb, outs;
  for (std::size_t i = 0; i < d.runs.size(); ++i) {
    const auto& x = d.runs[i];
    const std::string k = "zeta_" + fmt(x.zeta, 2);
    r.metric(k + ".min_hand_distance", x.min_hand_distance, "m",
             "> 0; larger with damping (Fig. 6)");
    r.metric(k + ".min_wrist_distance", x.min_wrist_distance, "m");
    r.metric(k + ".min_any_distance", x.min_any_distance, "m", "> 0: no contact");
    r.metric(k + ".impact_kinetic_energy", x.impact_kinetic_energy, "J");
    r.metric(k + ".rebound_kinetic_energy", x.rebound_kinetic_energy, "J",
             x.zeta == 0 ? "= impact (no energy taken out)" : "");
    r.metric(k + ".impact_speed", x.impact_speed, "m/s", "sqrt(2T/m_arm)");
    r.metric(k + ".rebound_speed", x.rebound_speed, "m/s", "decreases with zeta (Fig. 6 top)");
    r.metric(k + ".impact_normal_speed", x.impact_normal_speed, "m/s", "-d' of the hand pair");
    r.metric(k + ".rebound_normal_speed", x.rebound_normal_speed, "m/s", "d' of the hand pair");
    r.metric(k + ".impact_tcp_speed", x.impact_tcp_speed, "m/s");
    r.metric(k + ".rebound_tcp_speed", x.rebound_tcp_speed, "m/s");
    r.metric(k + ".absorbed_energy", x.absorbed_energy, "J",
             "about equal in all runs (<12 % deviation, footnote 5)");
    r.metric(k + ".dissipated_energy", x.dissipated_energy, "J", "0 without damping");
    r.metric(k + ".energy_drift", x.energy_drift, "J", x.zeta == 0 ? "0: no energy taken out" : "");
    r.metric(k + ".energy_loss", x.energy_loss, "J",
             x.zeta == 0 ? "0" : "> 0: the damping dissipates");
    r.metric(k + ".max_pairs_within_d0", x.max_active_pairs, "", "14 penetrated fields");
    no_contact =
        no_contact && x.min_any_distance > 0 && x.min_hand_distance > 0 && x.mujoco_contacts <= 0;
    all_left = all_left && x.entered && x.left;
    pen += (i ? ", " : "") + fmt(x.min_hand_distance, 4);
    reb += (i ? ", " : "") + fmt(x.rebound_speed, 3);
    outs += (i ? ", " : "") + (x.left ? fmt(x.t_out, 3) : std::string("never"));
    if (i > 0) {
      shrinks = shrinks && x.min_hand_distance > d.runs[i - 1].min_hand_distance;
      rebound_decreases = rebound_decreases && x.rebound_speed < d.runs[i - 1].rebound_speed;
    }
  }
  // The four runs' system checks as one (the same conditions over all cycles).
  RunInfo all;
  all.mode = d.runs.front().run.mode;
  all.bridge_overruns = 0;
  for (const auto& x : d.runs) {
    const RunInfo& i = x.run;
    all.steps += i.steps;
    all.cycles_seen += i.cycles_seen;
    all.states_missing += i.states_missing;
    all.commands_compared += i.commands_compared;
    all.max_command_difference = std::max(all.max_command_difference, i.max_command_difference);
    all.commands_not_fresh += i.commands_not_fresh;
    all.bridge_overruns = (all.bridge_overruns < 0 || i.bridge_overruns < 0)
                              ? -1
                              : all.bridge_overruns + i.bridge_overruns;
    all.reports_short += i.reports_short;
    all.wall_s += i.wall_s;
  }
  checkRun(all, r);
  const auto& u = d.runs.front();
  double emin = 1e9, emax = 0;
  for (const auto& x : d.runs) {
    emin = std::min(emin, x.absorbed_energy);
    emax = std::max(emax, x.absorbed_energy);
  }
  r.metric("arm_mass", u.arm_mass, "kg");
  r.metric("kinetic_energy0", u.kinetic_energy0, "J", "the same in every run");
  r.metric("absorbed_energy_spread", (emax - emin) / emax, "", "< 12 % (footnote 5)");
  r.check("no contact of the volumes", no_contact,
          "min pair distance over all runs > 0" +
              std::string(mode.services ? "" : ", no MuJoCo contact"));
  r.check("the hand pair enters d0 and leaves it again in every run", all_left,
          "leaves d0 at t = " + outs + " s");
  r.check("penetration of the field shrinks as zeta grows", shrinks,
          "min hand-hand distance " + pen + " m");
  r.check("zeta = 0: no energy taken out (T + sum V constant within 1 % of the throw)",
          u.energy_drift <= 0.01 * u.kinetic_energy0,
          "max |E - E0| " + fmt(u.energy_drift, 3) + " J of " + fmt(u.kinetic_energy0, 3) + " J");
  r.check("rebound at zeta = 0 within 10 % of the impact speed",
          u.impact_speed > 0 && std::abs(u.rebound_speed - u.impact_speed) <= 0.1 * u.impact_speed,
          "arm speed sqrt(2T/m): impact " + fmt(u.impact_speed, 4) + " m/s, rebound " +
              fmt(u.rebound_speed, 4) + " m/s (along the hand normal: " +
              fmt(u.impact_normal_speed, 4) + " / " + fmt(u.rebound_normal_speed, 4) + " m/s)");
  r.check("rebound speed decreases with zeta", rebound_decreases, "rebound " + reb + " m/s");
  r.discussion =
      "Table I parameters (F_max 25 N, d0 0.15 m, n_p 35), gravity compensation only (no "
      "joint-limit level, no lower level). "
      "All joints but the left arm's are braked (MujocoRobot::lockJoints / sim_bridge "
      "--lock-joints: the free arm moves with the "
      "braked robot's dynamics). The throw: the user pushes the left hand straight at the right "
      "hand, q'_f = M_ff^-1 J_f^T u, "
      "scaled to " +
      fmt(d.params.kinetic_energy, 3) +
      " J in every run; the bridge hands over to the controller in one cycle without "
      "start-up damping (exp1_bridge.yaml). Impact and rebound are the moments the hand-hand "
      "distance crosses d0; the arm's speed is "
      "its kinetic energy as the RMS speed over its mass, sqrt(2T/m_arm) (m_arm = " +
      fmt(u.arm_mass, 3) +
      " kg). With zeta = 0 every "
      "field is conservative: T + sum V stays constant (drift " +
      fmt(u.energy_drift, 2) +
      " J) and T after the field equals T before "
      "up to what the other fields hold at the two moments. The rate of the hand distance is "
      "reported too; it is not conserved in a "
      "7-DOF encounter (the arm turns while in the soft field), impact " +
      fmt(u.impact_normal_speed, 3) + " m/s, rebound " + fmt(u.rebound_normal_speed, 3) +
      " m/s. Absorbed energy: the work the hand-hand pair's forces (repulsion and damping, Eq. "
      "(23)) "
      "take from the arm until the deepest point; dissipated: the damping's net work. The paper "
      "reports the same trends (smaller "
      "penetration and slower return with damping) from a human throw, without these numbers.";
  if (!out.dir.empty()) {
    Table t;
    t.columns = {"t"};
    for (const auto& x : d.runs)
      for (const char* c : {"d_hh_", "d_hw_", "ddot_hh_", "F_hh_", "Fd_hh_", "T_", "E_"})
        t.columns.push_back(std::string(c) + fmt(x.zeta, 2));
    std::size_t rows = u.t.size();
    for (const auto& x : d.runs) rows = std::min(rows, x.t.size());
    for (std::size_t k = 0; k < rows; ++k) {
      std::vector<double> row{u.t[k]};
      for (const auto& x : d.runs)
        row.insert(row.end(),
                   {x.d_hh[k], x.d_hw[k], x.ddot_hh[k], x.F_hh[k], x.Fd_hh[k], x.T[k], x.E[k]});
      t.add(row);
    }
    writeTable(out, "exp1.csv", t, r);
    std::string g = gnuplotHeader(1100, 1100);
    g += "set output 'exp1_fig6.png'\nset multiplot layout 4,2 title 'Exp. #1 (Fig. 6): hand-hand "
         "and hand-wrist distance, hand-hand rate and "
         "forces; kinetic energy T and T + {/Symbol S}V of the left arm'\n";
    auto four = [&](int off, const std::string& yl, const std::string& extra) {
      std::string s = "set ylabel '" + yl + "'\nplot ";
      for (std::size_t i = 0; i < d.runs.size(); ++i)
        s += std::string(i ? ", " : "") + "'exp1.csv' u 1:" + std::to_string(2 + 7 * i + off) +
             " w l lw 2 t '{/Symbol z} = " + fmt(d.runs[i].zeta, 2) + "'";
      return s + extra + "\n";
    };
    const std::string d0line = ", 0.15 w l dt 2 lc 'black' t 'd_0'";
    g += "set yrange [0:0.3]\n" + four(0, "d hand-hand [m]", d0line) +
         four(1, "d hand-wrist [m]", d0line) + "set autoscale y\n" +
         four(2, "rate of d hand-hand [m/s]", "") + four(5, "T left arm [J]", "") +
         four(3, "F_{rep} hand-hand [N]", "") + four(4, "F_{damp} hand-hand [N]", "") +
         four(6, "T + {/Symbol S} V [J]", "") + "unset multiplot\n";
    plot(out, "exp1", g, {"exp1_fig6.png"}, r);
  }
  return r;
}

}  // namespace tauguard::experiments

#include "experiments/humanoid.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "controller/transition_shaping.hpp"
#include "services/cli/run_record.hpp"
#include "services/common/paths.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/pipeline/inproc_pipeline.hpp"

namespace tauguard::experiments {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string expConfig(const std::string& f) { return configDir() + "/experiments/" + f; }

/// The in-process system with brakes on every joint whose name does not start with \p free_prefix.
class Rig {
 public:
  Rig(const std::string& controller_yaml, const std::string& scene, const std::string& free_prefix) : p_(makeConfig(controller_yaml, scene)) {
    const auto& m = p_.model();
    q0_ = Eigen::Map<const Eigen::VectorXd>(p_.scene()->q0.data(), m.nv);
    for (int k = 0; k < m.nv; ++k)
      if (m.joints[static_cast<std::size_t>(k)].name.rfind(free_prefix, 0) == 0) free_.push_back(k);
    q_ = qd_ = tau_ = Eigen::VectorXd::Zero(m.nv);
  }
  pipeline::InprocPipeline& p() { return p_; }
  const Eigen::VectorXd& q0() const { return q0_; }
  const std::vector<int>& freeJoints() const { return free_; }

  /// Brakes: locked joints back to q0, zero velocity (after each cycle).
  void lock() {
    p_.sim().read(q_, qd_, tau_);
    Eigen::VectorXd q = q0_, qd = Eigen::VectorXd::Zero(q0_.size());
    for (const int k : free_) {
      q[k] = q_[k];
      qd[k] = qd_[k];
    }
    p_.sim().setState(q, qd);
  }
  void step() {
    p_.step();
    lock();
  }
  /// The law's status of the pair between two links this cycle, or null if not in range.
  const controller::PairStatus* pair(int la, int lb) const {
    const auto& law = p_.controller().law();
    for (int s = 0; s < law.n_pairs; ++s) {
      const auto& st = law.pairs[static_cast<std::size_t>(s)];
      const ContactPair& cp = p_.report().pairs[static_cast<std::size_t>(st.input_index)];
      if ((cp.link_a == la && cp.link_b == lb) || (cp.link_a == lb && cp.link_b == la)) return &st;
    }
    return nullptr;
  }
  int mujocoContacts() { return p_.sim().contacts(); }

 private:
  static pipeline::InprocConfig makeConfig(const std::string& c, const std::string& s) {
    pipeline::InprocConfig ic;
    ic.controller_config = c;
    ic.scene = s;
    return ic;
  }
  pipeline::InprocPipeline p_;
  Eigen::VectorXd q0_, q_, qd_, tau_;
  std::vector<int> free_;
};

/// The controller YAML with collision.zeta replaced (written next to the outputs or to a temp dir).
std::string exp1ConfigWithZeta(double zeta) {
  std::ifstream in(expConfig("exp1.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "  zeta: 0.0";
  const auto pos = text.find(key);
  if (pos == std::string::npos) throw std::runtime_error(expConfig("exp1.yaml") + ": collision.zeta line '  zeta: 0.0' not found");
  text.replace(pos, key.size(), "  zeta: " + fmt(zeta, 6));
  const auto dir = std::filesystem::temp_directory_path() / ("tauguard_exp1_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / ("exp1_zeta_" + fmt(zeta, 3) + ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}


}  // namespace

// ============================================================================ Experiment #1

Exp1Data computeExp1(const Exp1Params& prm) {
  Exp1Data data;
  data.params = prm;
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  for (const double zeta : prm.zetas) {
    const std::string cfg = exp1ConfigWithZeta(zeta);
    Rig rig(cfg, expConfig("exp1_scene.yaml"), "left_arm_joint_");
    std::filesystem::remove(cfg);
    auto& p = rig.p();
    const model::Model& m = p.model();
    const int lh = m.linkIndex("left_hand"), rh = m.linkIndex("right_hand");
    // Initial velocity: the left TCP toward the right hand (-y), scaled to the kinetic energy.
    model::Data kin(m);
    model::forwardKinematics(m, kin, rig.q0());
    model::crba(m, kin);
    model::Matrix6X J(6, m.nv);
    model::linkJacobian(m, kin, m.linkIndex("left_tcp"), J);
    const auto& fj = rig.freeJoints();
    Eigen::MatrixXd Jv(3, static_cast<Eigen::Index>(fj.size())), Ma(fj.size(), fj.size());
    for (std::size_t a = 0; a < fj.size(); ++a) {
      Jv.col(static_cast<Eigen::Index>(a)) = J.block(0, fj[a], 3, 1);
      for (std::size_t b = 0; b < fj.size(); ++b) Ma(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = kin.M(fj[a], fj[b]);
    }
    Eigen::VectorXd qa = Jv.completeOrthogonalDecomposition().solve(Eigen::Vector3d(0, -1, 0));
    if (prm.throw_direction.size() == fj.size()) qa = Eigen::Map<const Eigen::VectorXd>(prm.throw_direction.data(), static_cast<Eigen::Index>(fj.size()));
    qa *= std::sqrt(2 * prm.kinetic_energy / qa.dot(Ma * qa));
    Eigen::VectorXd qd0 = Eigen::VectorXd::Zero(m.nv);
    for (std::size_t a = 0; a < fj.size(); ++a) qd0[fj[a]] = qa[static_cast<Eigen::Index>(a)];
    p.sim().setState(rig.q0(), qd0);

    Exp1Run r;
    r.zeta = zeta;
    r.kinetic_energy0 = 0.5 * qa.dot(Ma * qa);
    cli::LinkDistance dist_hh(setup, "left_hand", "right_hand"), dist_hw(setup, "left_hand", "right_arm_link_7");
    const double d0 = 0.15, dt = 0.001;
    const long steps = std::lround(prm.duration / dt);
    r.min_hand_distance = r.min_wrist_distance = r.min_any_distance = 1e9;
    bool inside = false, entered = false, left = false, reached_min = false;
    double prev_d = kNaN, work_in = 0;
    for (long k = 0; k < steps; ++k) {
      const double t = p.time();
      rig.step();
      const Eigen::VectorXd& q = p.q();
      const double dhh = dist_hh(q), dhw = dist_hw(q);
      const double ddot = std::isfinite(prev_d) ? (dhh - prev_d) / dt : 0.0;
      r.min_hand_distance = std::min(r.min_hand_distance, dhh);
      r.min_wrist_distance = std::min(r.min_wrist_distance, dhw);
      const double md = p.controller().minDistance();
      if (std::isfinite(md)) r.min_any_distance = std::min(r.min_any_distance, md);
      int active = 0;
      const auto& law = p.controller().law();
      for (int s = 0; s < law.n_pairs; ++s) active += law.pairs[static_cast<std::size_t>(s)].distance < d0;
      r.max_active_pairs = std::max(r.max_active_pairs, active);
      r.mujoco_contacts += rig.mujocoContacts() > 0;
      double F = 0, Fd = 0, power = 0, pdamp = 0;
      if (const controller::PairStatus* st = rig.pair(lh, rh)) {
        F = st->field.F;
        const Eigen::Vector2d v(st->ddot_i, st->ddot_j);
        const Eigen::Vector2d fd = -st->D * v;
        Fd = fd[1];  // damping force on the j side along e
        pdamp = v.dot(fd);
        power = F * (st->ddot_j - st->ddot_i) + pdamp;  // Eq. (23): the pair's power on the arm
      }
      if (!entered && std::isfinite(prev_d) && prev_d > d0 && dhh <= d0) {
        entered = inside = true;
        r.impact_speed = -ddot;
      }
      if (inside && !reached_min && ddot >= 0 && k > 0) reached_min = true;
      if (inside && !reached_min) work_in += -power * dt;
      if (inside) r.dissipated_energy += -pdamp * dt;
      // Rebound: the fastest separation after the deepest point, until the hand leaves the field.
      if (inside && reached_min) r.rebound_speed = std::max(r.rebound_speed, ddot);
      if (inside && !left && prev_d <= d0 && dhh > d0) {
        left = true;
        inside = false;
      }
      r.t.push_back(t);
      r.d_hh.push_back(dhh);
      r.d_hw.push_back(dhw);
      r.ddot_hh.push_back(ddot);
      r.F_hh.push_back(F);
      r.Fd_hh.push_back(Fd);
      prev_d = dhh;
    }
    r.penetration = d0 - r.min_hand_distance;
    r.absorbed_energy = work_in;
    data.runs.push_back(std::move(r));
  }
  return data;
}

ExperimentResult runExp1(const OutputOptions& out, const RunMode& mode) {
  if (mode.services) throw std::runtime_error("exp1: not available as processes");
  ExperimentResult r;
  r.name = "exp1";
  r.title = "Exp. #1 (Sec. II-D, Table I, Fig. 6): left arm thrown onto the right arm, zeta = 0, 0.7, 1.0, 1.3";
  r.mode = "inproc";
  const Exp1Data d = computeExp1();
  bool no_contact = true, shrinks = true, rebound_decreases = true;
  std::string pen, reb;
  for (std::size_t i = 0; i < d.runs.size(); ++i) {
    const auto& x = d.runs[i];
    const std::string k = "zeta_" + fmt(x.zeta, 2);
    r.metric(k + ".min_hand_distance", x.min_hand_distance, "m", "> 0; larger with damping (Fig. 6)");
    r.metric(k + ".min_wrist_distance", x.min_wrist_distance, "m");
    r.metric(k + ".min_any_distance", x.min_any_distance, "m", "> 0: no contact");
    r.metric(k + ".impact_speed", x.impact_speed, "m/s");
    r.metric(k + ".rebound_speed", x.rebound_speed, "m/s", "decreases with zeta (Fig. 6 top)");
    r.metric(k + ".absorbed_energy", x.absorbed_energy, "J", "about equal in all runs (<12 % deviation, footnote 5)");
    r.metric(k + ".dissipated_energy", x.dissipated_energy, "J", "0 without damping");
    r.metric(k + ".max_pairs_within_d0", x.max_active_pairs, "", "14 penetrated fields");
    no_contact = no_contact && x.min_any_distance > 0 && x.min_hand_distance > 0 && x.mujoco_contacts == 0;
    pen += (i ? ", " : "") + fmt(x.min_hand_distance, 4);
    reb += (i ? ", " : "") + fmt(x.rebound_speed, 3);
    if (i > 0) {
      shrinks = shrinks && x.min_hand_distance > d.runs[i - 1].min_hand_distance;
      rebound_decreases = rebound_decreases && x.rebound_speed <= d.runs[i - 1].rebound_speed;
    }
  }
  const auto& u = d.runs.front();
  double emin = 1e9, emax = 0;
  for (const auto& x : d.runs) {
    emin = std::min(emin, x.absorbed_energy);
    emax = std::max(emax, x.absorbed_energy);
  }
  r.metric("absorbed_energy_spread", (emax - emin) / emax, "", "< 12 % (footnote 5)");
  r.check("no contact of the volumes", no_contact, "min pair distance over all runs > 0, no MuJoCo contact");
  r.check("penetration of the field shrinks as zeta grows", shrinks, "min hand-hand distance " + pen + " m");
  r.check("rebound at zeta = 0 within 10 % of the impact speed",
          u.impact_speed > 0 && std::abs(u.rebound_speed - u.impact_speed) <= 0.1 * u.impact_speed,
          "impact " + fmt(u.impact_speed, 4) + " m/s, rebound " + fmt(u.rebound_speed, 4) + " m/s");
  r.check("rebound speed decreases with zeta", rebound_decreases && d.runs.back().rebound_speed < u.rebound_speed, "rebound " + reb + " m/s");
  r.discussion =
      "Table I parameters (F_max 25 N, d0 0.15 m, n_p 35), gravity compensation only (no joint-limit level, no lower level). "
      "The user's throw is an initial joint velocity of the left arm (minimum-norm, left TCP toward −y) scaled to the same kinetic "
      "energy, " + fmt(d.params.kinetic_energy, 3) + " J, in every run; all other joints are held by simulated brakes "
      "(reset to their initial position and zero velocity after every cycle). Impact and rebound speeds are the hand-hand distance "
      "rate where it crosses d0 inward and outward. Absorbed energy: the work the hand-hand pair's forces (repulsion and damping, "
      "Eq. (23)) take from the arm until the deepest point; dissipated: the damping's net work. The paper reports the same trends "
      "(smaller penetration and slower return with damping) from a human throw, without these numbers.";
  if (!out.dir.empty()) {
    Table t;
    t.columns = {"t"};
    for (const auto& x : d.runs)
      for (const char* c : {"d_hh_", "d_hw_", "ddot_hh_", "F_hh_", "Fd_hh_"}) t.columns.push_back(std::string(c) + fmt(x.zeta, 2));
    for (std::size_t k = 0; k < u.t.size(); ++k) {
      std::vector<double> row{u.t[k]};
      for (const auto& x : d.runs) row.insert(row.end(), {x.d_hh[k], x.d_hw[k], x.ddot_hh[k], x.F_hh[k], x.Fd_hh[k]});
      t.add(row);
    }
    writeTable(out, "exp1.csv", t, r);
    std::string g = gnuplotHeader(1100, 900);
    g += "set output 'exp1_fig6.png'\nset multiplot layout 3,2 title 'Fig. 6: left hand - right hand (left) and left hand - right wrist (right)'\n";
    auto four = [&](int off, const std::string& yl) {
      std::string s = "set ylabel '" + yl + "'\nplot ";
      for (std::size_t i = 0; i < d.runs.size(); ++i)
        s += std::string(i ? ", " : "") + "'exp1.csv' u 1:" + std::to_string(2 + 5 * i + off) + " w l lw 2 t '{/Symbol z} = " + fmt(d.runs[i].zeta, 2) + "'";
      return s + "\n";
    };
    g += four(0, "d hand-hand [m]") + four(1, "d hand-wrist [m]") + four(2, "d' hand-hand [m/s]") + "set ylabel ''\nunset key\nplot 0 notitle\nset key\n" +
         four(3, "F_{rep} hand-hand [N]") + four(4, "F_{damp} hand-hand [N]") + "unset multiplot\n";
    plot(out, "exp1", g, {"exp1_fig6.png"}, r);
  }
  return r;
}

}  // namespace tauguard::experiments

#include "experiments/system_run.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "collision_server/collision_model.hpp"
#include "controller/parameters.hpp"
#include "controller/scene.hpp"
#include "experiments/experiment_common.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/process.hpp"
#include "services/pipeline/inproc_pipeline.hpp"

namespace tauguard::experiments {

std::string experimentConfig(const std::string& file) { return configDir() + "/experiments/" + file; }

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The model indices of \p names. \throws std::runtime_error naming an unknown joint.
std::vector<int> jointIndices(const model::Model& m, const std::vector<std::string>& names) {
  std::vector<int> out;
  for (const auto& n : names) {
    const int k = m.jointIndex(n);
    if (k < 0) throw std::runtime_error("locked joint '" + n + "' is not a joint of " + m.name);
    out.push_back(k);
  }
  return out;
}

void checkInitialVelocity(const RunSpec& spec, int nv) {
  if (!spec.dq0.empty() && static_cast<int>(spec.dq0.size()) != nv)
    throw std::runtime_error("dq0 has " + std::to_string(spec.dq0.size()) + " entries, the robot " + std::to_string(nv) + " joints");
}

RunInfo runInproc(const RunSpec& spec, const std::function<void(const Cycle&)>& fn) {
  const auto t0 = Clock::now();
  pipeline::InprocConfig ic;
  ic.robot = spec.robot;
  ic.scene = spec.scene;
  ic.controller_config = spec.controller;
  ic.bridge_config = spec.bridge_config;
  pipeline::InprocPipeline p(ic);
  const model::Model& m = p.model();
  checkInitialVelocity(spec, m.nv);
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(p.scene()->q0.data(), m.nv);
  const Eigen::VectorXd dq0 = spec.dq0.empty() ? Eigen::VectorXd::Zero(m.nv) : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(spec.dq0.data(), m.nv));
  if (!spec.locked_joints.empty()) p.sim().lockJoints(jointIndices(m, spec.locked_joints), q0);  // what sim_bridge --lock-joints does
  p.sim().setState(q0, dq0);
  RunInfo info;
  info.mode = "inproc";
  info.steps = std::lround(spec.duration / 0.001);
  for (long k = 0; k < info.steps; ++k) {
    Cycle c;
    c.seq = p.seq();
    c.t = p.time();
    p.step();
    c.q = &p.q();  // state seq, which step() read first and answered
    c.qd = &p.qd();
    c.controller = &p.controller();
    c.report = &p.report();
    c.mujoco_contacts = p.sim().contacts();
    info.reports_short += p.report().reporting_distance < controller::reachDistance(p.controller().config()) - 1e-12;
    fn(c);
    ++info.cycles_seen;
  }
  info.wall_s = secondsSince(t0);
  return info;
}

/// States and commands of the control streams, recorded on a thread (first sample per seq).
class Recorder {
 public:
  Recorder(int domain, int nv) : nv_(nv) {
    dds::DdsOptions o;
    o.domain_id = domain;
    o.profiles_file = configDir() + "/dds_profiles.xml";
    participant_ = std::make_unique<dds::Participant>(o, "experiment_recorder");
    states_ = std::make_unique<dds::Reader<msg::JointState, msg::JointStatePubSubType>>(*participant_, "joint_state", "recorder.joint_state");
    commands_ = std::make_unique<dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType>>(*participant_, "torque_command",
                                                                                                 "recorder.torque_command");
    reports_ = std::make_unique<dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType>>(*participant_, "latency_report");
    thread_ = std::thread([this] { run(); });
  }
  ~Recorder() {
    stop_ = true;
    thread_.join();
  }
  struct State {
    Eigen::VectorXd q, qd;
  };
  struct Command {
    Eigen::VectorXd tau;
    int contacts = 0;
  };
  std::map<std::uint64_t, State> states() {
    std::lock_guard<std::mutex> l(m_);
    return states_map_;
  }
  std::map<std::uint64_t, Command> commands() {
    std::lock_guard<std::mutex> l(m_);
    return commands_map_;
  }
  long bridgeOverruns() {
    std::lock_guard<std::mutex> l(m_);
    return bridge_overruns_;
  }

 private:
  void run() {
    msg::JointState js;
    msg::TorqueCommand tc;
    msg::LatencyReport lr;
    while (!stop_) {
      states_->waitForData(std::chrono::milliseconds(1));
      std::lock_guard<std::mutex> l(m_);
      while (states_->take(js))
        if (static_cast<int>(js.n()) == nv_ && !states_map_.count(js.header().seq()))
          states_map_[js.header().seq()] = {Eigen::Map<const Eigen::VectorXd>(js.q().data(), nv_), Eigen::Map<const Eigen::VectorXd>(js.dq().data(), nv_)};
      while (commands_->take(tc))
        if (static_cast<int>(tc.n()) == nv_ && !commands_map_.count(tc.header().seq()))
          commands_map_[tc.header().seq()] = {Eigen::Map<const Eigen::VectorXd>(tc.tau().data(), nv_), static_cast<int>(tc.contacts())};
      while (reports_->take(lr))
        if (std::string(lr.process().data()) == "sim_bridge") bridge_overruns_ = static_cast<long>(lr.overruns());
    }
  }
  int nv_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<msg::JointState, msg::JointStatePubSubType>> states_;
  std::unique_ptr<dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType>> commands_;
  std::unique_ptr<dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType>> reports_;
  std::mutex m_;
  std::map<std::uint64_t, State> states_map_;
  std::map<std::uint64_t, Command> commands_map_;
  long bridge_overruns_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::string joinNumbers(const std::vector<double>& v) {
  std::string s;
  char buf[40];
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", v[k]);
    if (k) s += ',';
    s += buf;
  }
  return s;
}

RunInfo runServices(const RunSpec& spec, const RunMode& mode, const std::function<void(const Cycle&)>& fn) {
  const auto t0 = Clock::now();
  const collision::RobotSetup setup = collision::loadRobot(spec.robot);
  const model::Model& m = setup.model;
  const controller::Scene scene = controller::loadScene(spec.scene, m.nv);
  checkInitialVelocity(spec, m.nv);
  jointIndices(m, spec.locked_joints);  // unknown names fail here, not in the bridge
  RunInfo info;
  info.mode = "services";
  info.steps = std::lround(spec.duration / 0.001);
  info.domain = mode.domain >= 0 ? mode.domain : 150 + static_cast<int>(::getpid() % 50);
  const std::string bin = mode.bin_dir.empty() ? node::executableDir() : mode.bin_dir;
  const bool own_logs = mode.log_dir.empty();
  const std::filesystem::path logs =
      own_logs ? std::filesystem::temp_directory_path() / ("tauguard-experiment-" + std::to_string(::getpid()) + "-" + std::to_string(info.domain))
               : std::filesystem::path(mode.log_dir);
  std::filesystem::create_directories(logs);
  const std::string domain = std::to_string(info.domain);
  std::vector<node::ChildProcess> children;
  auto stopAll = [&] {
    for (auto it = children.rbegin(); it != children.rend(); ++it)
      if (it->pid > 0 && it->exit_code < 0) node::stopProcess(*it, SIGINT, std::chrono::seconds(5));
  };
  auto spawn = [&](const std::string& name, std::vector<std::string> argv) {
    const std::string exe = bin + "/tauguard_" + name;
    if (!std::filesystem::exists(exe)) throw std::runtime_error(exe + " not found (build it, or give the folder of the tauguard_* programs)");
    argv.insert(argv.begin(), exe);
    argv.insert(argv.end(), {"--domain", domain});
    children.push_back(node::spawnProcess(name, argv, (logs / (name + ".log")).string()));
  };
  std::map<std::uint64_t, Recorder::State> states;
  std::map<std::uint64_t, Recorder::Command> commands;
  {
    Recorder rec(info.domain, m.nv);  // subscribed before the bridge starts
    try {
      spawn("collision_server", {"--robot", spec.robot});
      spawn("controller", {"--robot", setup.urdf_path, "--scene", spec.scene, "--config", spec.controller, "--lockstep", "--status-every", "1000"});
      // The bridge waits for its 3 joint_state readers: collision server, controller, this recorder.
      std::vector<std::string> bridge_args{"--robot", setup.urdf_path, "--q0", joinNumbers(scene.q0), "--lockstep", "--steps", std::to_string(info.steps),
                                           "--wait-subscribers", "3"};
      if (!spec.bridge_config.empty()) bridge_args.insert(bridge_args.end(), {"--config", spec.bridge_config});
      if (!spec.dq0.empty()) bridge_args.insert(bridge_args.end(), {"--dq0", joinNumbers(spec.dq0)});
      if (!spec.locked_joints.empty()) {
        std::string list;
        for (const auto& n : spec.locked_joints) {
          if (!list.empty()) list += ',';
          list += n;
        }
        bridge_args.insert(bridge_args.end(), {"--lock-joints", list});
      }
      spawn("sim_bridge", bridge_args);
      auto& bridge = children.back();
      const auto give_up = t0 + std::chrono::duration<double>(mode.timeout_s);
      for (;;) {
        if (node::waitProcess(bridge, std::chrono::milliseconds(20))) break;
        for (auto& c : children)
          if (&c != &bridge && node::waitProcess(c, std::chrono::milliseconds(0)))
            throw std::runtime_error(c.name + " exited early (code " + std::to_string(c.exit_code) + "); log " + (logs / (c.name + ".log")).string());
        if (Clock::now() > give_up) throw std::runtime_error("the lockstep run did not finish within " + fmt(mode.timeout_s, 3) + " s; logs in " + logs.string());
      }
      if (bridge.exit_code != 0) throw std::runtime_error("sim_bridge ended with code " + std::to_string(bridge.exit_code) + "; log " + (logs / "sim_bridge.log").string());
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last samples in flight
    } catch (...) {
      stopAll();
      throw;
    }
    stopAll();
    states = rec.states();
    commands = rec.commands();
    info.bridge_overruns = rec.bridgeOverruns();
  }
  if (own_logs) {
    std::error_code ec;
    std::filesystem::remove_all(logs, ec);
  }

  // Replay: the law's internals for every recorded state, and the check that they are the processes'.
  collision::CollisionData cd(m, setup.collision);
  const controller::Config law = controller::loadConfigFile(spec.controller);
  controller::ControllerCore core(m, law, &scene, 0.001, 2.0);
  Eigen::VectorXd q(m.nv), qd(m.nv);
  for (long k = 0; k < info.steps; ++k) {
    const auto s = states.find(static_cast<std::uint64_t>(k));
    if (s == states.end()) {
      ++info.states_missing;
      if (k != 0) continue;
      q = Eigen::Map<const Eigen::VectorXd>(scene.q0.data(), m.nv);  // the bridge starts at q0 (at rest or with dq0): anchors the scene as the controller did
      if (spec.dq0.empty()) qd.setZero();
      else qd = Eigen::Map<const Eigen::VectorXd>(spec.dq0.data(), m.nv);
    } else {
      q = s->second.q;
      qd = s->second.qd;
    }
    const collision::DistanceReport& r = collision::computeDistances(m, setup.collision, cd, q);
    controller::ContactReport report{std::span<const ContactPair>(r.pairs.data(), static_cast<std::size_t>(r.num_pairs)), r.reporting_distance,
                                     r.cutoff_distance, r.overflow};
    info.reports_short += r.reporting_distance < controller::reachDistance(law) - 1e-12;
    const Eigen::VectorXd& tau = core.compute(static_cast<std::uint64_t>(k), q, qd, controller::Contacts::Fresh, report);
    if (const auto c = commands.find(static_cast<std::uint64_t>(k)); c != commands.end()) {
      ++info.commands_compared;
      info.commands_not_fresh += c->second.contacts != 0;
      info.max_command_difference = std::max(info.max_command_difference, (tau - c->second.tau).cwiseAbs().maxCoeff());
    }
    if (s == states.end()) continue;
    Cycle c;
    c.seq = static_cast<std::uint64_t>(k);
    c.t = static_cast<double>(k) * 0.001;
    c.q = &q;
    c.qd = &qd;
    c.controller = &core;
    c.report = &r;
    fn(c);
    ++info.cycles_seen;
  }
  info.wall_s = secondsSince(t0);
  return info;
}

}  // namespace

RunInfo runSystem(const RunSpec& spec, const RunMode& mode, const std::function<void(const Cycle&)>& fn) {
  return mode.services ? runServices(spec, mode, fn) : runInproc(spec, fn);
}

void checkRun(const RunInfo& i, ExperimentResult& r) {
  r.metric("run.wall_time", i.wall_s, "s");
  r.check("the collision report reaches the law's max(d0, z2) in every cycle", i.reports_short == 0,
          fmt(static_cast<double>(i.reports_short), 6) + " cycles short (pairs between the reporting distance and z2 would be unseen, and jump in)");
  if (i.mode != "services") return;
  r.metric("run.states_missing", static_cast<double>(i.states_missing), "", "best-effort recorder; the pipeline itself is lockstep");
  r.metric("run.max_command_difference", i.max_command_difference, "Nm");
  r.check("services: the processes' commands equal the law replayed on the recorded states",
          i.commands_compared >= i.steps * 9 / 10 && i.max_command_difference <= 1e-9 && i.commands_not_fresh == 0,
          fmt(static_cast<double>(i.commands_compared), 6) + " of " + fmt(static_cast<double>(i.steps), 6) + " commands compared, max difference " +
              fmt(i.max_command_difference, 3) + " Nm, " + fmt(static_cast<double>(i.commands_not_fresh), 3) + " not computed with fresh pairs");
  r.check("services: lockstep complete (no state given up, >= 95 % recorded)",
          i.bridge_overruns == 0 && i.states_missing <= i.steps / 20,
          "bridge overruns " + fmt(static_cast<double>(i.bridge_overruns), 3) + ", states missing in the recording " + fmt(static_cast<double>(i.states_missing), 4));
}

}  // namespace tauguard::experiments

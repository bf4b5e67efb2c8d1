#include "apps/experiments/system_run.hpp"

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

#include "services/collision/collision_model.hpp"
#include "controller/parameters.hpp"
#include "controller/scene.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "apps/experiments/experiment_common.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "apps/launch/launcher.hpp"
#include "apps/launch/system_recorder.hpp"
#include "apps/pipeline/inproc_pipeline.hpp"

namespace tauguard::experiments {

std::string experimentConfig(const std::string& file) {
  return configDir() + "/experiments/" + file;
}

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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
    throw std::runtime_error("dq0 has " + std::to_string(spec.dq0.size()) + " entries, the robot " +
                             std::to_string(nv) + " joints");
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
  const Eigen::VectorXd dq0 =
      spec.dq0.empty() ? Eigen::VectorXd::Zero(m.nv)
                       : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(spec.dq0.data(), m.nv));
  if (!spec.locked_joints.empty())
    p.sim().lockJoints(jointIndices(m, spec.locked_joints),
                       q0);  // what sim_bridge --lock-joints does
  p.sim().setState(q0, dq0);
  RunInfo info;
  info.mode = "inproc";
  info.steps = std::lround(spec.duration / p.period());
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
    info.reports_short +=
        p.report().reporting_distance < controller::reachDistance(p.controller().config()) - 1e-12;
    fn(c);
    ++info.cycles_seen;
  }
  info.wall_s = secondsSince(t0);
  return info;
}

RunInfo runServices(const RunSpec& spec, const RunMode& mode,
                    const std::function<void(const Cycle&)>& fn) {
  const auto t0 = Clock::now();
  const collision::RobotSetup setup = collision::loadRobot(spec.robot);
  const model::Model& m = setup.model;
  const controller::Scene scene = controller::loadScene(spec.scene, m.nv);
  checkInitialVelocity(spec, m.nv);
  jointIndices(m, spec.locked_joints);  // unknown names fail here, not in the bridge
  RunInfo info;
  info.mode = "services";
  // The control period is the bridge's (its config), for the steps, the controller and the replay.
  const double period =
      bridge::loadBridgeConfig(spec.bridge_config.empty() ? configDir() + "/bridge.yaml"
                                                          : spec.bridge_config)
          .period;
  info.steps = std::lround(spec.duration / period);
  info.domain = mode.domain >= 0 ? mode.domain : 150 + static_cast<int>(::getpid() % 50);
  const bool own_logs = mode.log_dir.empty();
  launch::SystemOptions so;
  so.domain = info.domain;
  so.bin_dir = mode.bin_dir;
  so.log_dir = own_logs ? (std::filesystem::temp_directory_path() /
                           ("tauguard-experiment-" + std::to_string(::getpid()) + "-" +
                            std::to_string(info.domain)))
                              .string()
                        : mode.log_dir;
  so.stop_timeout = std::chrono::seconds(5);
  so.security_dir = mode.security_dir;
  launch::RunPlan plan;
  plan.services = {
      launch::service("collision_server", {"--robot", spec.robot}),
      launch::service("controller", {"--robot", setup.urdf_path, "--scene", spec.scene, "--config",
                                     spec.controller, "--lockstep", "--status-every", "1000",
                                     "--period", launch::joinNumbers({period})})};
  // The bridge waits for its 3 joint_state readers: collision server, controller, this recorder.
  std::vector<std::string> bridge_args{"--robot",
                                       setup.urdf_path,
                                       "--q0",
                                       launch::joinNumbers(scene.q0),
                                       "--lockstep",
                                       "--steps",
                                       std::to_string(info.steps),
                                       "--wait-subscribers",
                                       "3"};
  if (!spec.bridge_config.empty())
    bridge_args.insert(bridge_args.end(), {"--config", spec.bridge_config});
  if (!spec.dq0.empty())
    bridge_args.insert(bridge_args.end(), {"--dq0", launch::joinNumbers(spec.dq0)});
  if (!spec.locked_joints.empty()) {
    std::string list;
    for (const auto& n : spec.locked_joints) {
      if (!list.empty()) list += ',';
      list += n;
    }
    bridge_args.insert(bridge_args.end(), {"--lock-joints", list});
  }
  plan.driver = launch::service("sim_bridge", bridge_args);
  plan.max_wall_s = mode.timeout_s;
  plan.last_state = static_cast<std::uint64_t>(info.steps - 1);
  std::map<std::uint64_t, msg::JointState> states;
  std::map<std::uint64_t, msg::TorqueCommand> commands;
  {
    // The recorder subscribes before the bridge starts.
    const dds::DdsOptions o = launch::recorderOptions(info.domain, mode.security_dir);
    // Recreated by the launcher's discovery wait when its handshake with a service stalls.
    dds::Recreatable<launch::RecorderParts> recorder("the experiment's recorder", [&](int) {
      return std::make_unique<launch::RecorderParts>(o, "experiment_recorder",
                                                     static_cast<std::uint32_t>(m.nv));
    });
    launch::Launcher launcher(so);
    const launch::RunOutcome outcome = launch::runSystem(launcher, recorder, plan);
    node::SystemRecorder& rec = recorder.get().recorder;
    if (!outcome.ok())
      throw std::runtime_error("the lockstep run failed: " + outcome.describe() + "\nlogs in " +
                               launcher.logDir());
    states = rec.states();
    commands = rec.commands();
    const auto reports = rec.reports();
    if (const auto it = reports.find("sim_bridge"); it != reports.end())
      info.bridge_overruns = static_cast<long>(it->second.overruns());
  }
  if (own_logs) {
    std::error_code ec;
    std::filesystem::remove_all(so.log_dir, ec);
  }

  // Replay: the law's internals for every recorded state, and the check that they are the
  // processes'.
  collision::CollisionData cd(m, setup.collision);
  const controller::Config law = controller::loadConfigFile(spec.controller);
  controller::ControllerCore core(m, law, &scene, period, 2.0, &setup.collision);
  Eigen::VectorXd q(m.nv), qd(m.nv);
  for (long k = 0; k < info.steps; ++k) {
    const auto s = states.find(static_cast<std::uint64_t>(k));
    if (s == states.end()) {
      ++info.states_missing;
      if (k != 0) continue;
      q = Eigen::Map<const Eigen::VectorXd>(scene.q0.data(),
                                            m.nv);  // the bridge starts at q0 (at rest or with
                                                    // dq0): anchors the scene as the controller did
      if (spec.dq0.empty())
        qd.setZero();
      else
        qd = Eigen::Map<const Eigen::VectorXd>(spec.dq0.data(), m.nv);
    } else {
      q = Eigen::Map<const Eigen::VectorXd>(s->second.q().data(), m.nv);
      qd = Eigen::Map<const Eigen::VectorXd>(s->second.dq().data(), m.nv);
    }
    const collision::DistanceReport& r = collision::computeDistances(m, setup.collision, cd, q);
    controller::ContactReport report{
        std::span<const ContactPair>(r.pairs.data(), static_cast<std::size_t>(r.num_pairs)),
        r.reporting_distance, r.cutoff_distance, r.overflow};
    info.reports_short += r.reporting_distance < controller::reachDistance(law) - 1e-12;
    const Eigen::VectorXd& tau =
        core.compute(static_cast<std::uint64_t>(k), q, qd, controller::Contacts::Fresh, report);
    if (const auto c = commands.find(static_cast<std::uint64_t>(k)); c != commands.end()) {
      ++info.commands_compared;
      info.commands_not_fresh += c->second.contacts() != 0;
      info.max_command_difference =
          std::max(info.max_command_difference,
                   (tau - Eigen::Map<const Eigen::VectorXd>(c->second.tau().data(), m.nv))
                       .cwiseAbs()
                       .maxCoeff());
    }
    if (s == states.end()) continue;
    Cycle c;
    c.seq = static_cast<std::uint64_t>(k);
    c.t = static_cast<double>(k) * period;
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

RunInfo runSystem(const RunSpec& spec, const RunMode& mode,
                  const std::function<void(const Cycle&)>& fn) {
  return mode.services ? runServices(spec, mode, fn) : runInproc(spec, fn);
}

void checkRun(const RunInfo& i, ExperimentResult& r) {
  r.metric("run.wall_time", i.wall_s, "s");
  r.check("the collision report reaches the law's max(d0, z2) in every cycle", i.reports_short == 0,
          fmt(static_cast<double>(i.reports_short), 6) +
              " cycles short (pairs between the reporting distance and z2 would be unseen, and "
              "jump in)");
  if (i.mode != "services") return;
  r.metric("run.states_missing", static_cast<double>(i.states_missing), "",
           "best-effort recorder; the pipeline itself is lockstep");
  r.metric("run.max_command_difference", i.max_command_difference, "Nm");
  r.check("services: the processes' commands equal the law replayed on the recorded states",
          i.commands_compared >= i.steps * 9 / 10 && i.max_command_difference <= 1e-9 &&
              i.commands_not_fresh == 0,
          fmt(static_cast<double>(i.commands_compared), 6) + " of " +
              fmt(static_cast<double>(i.steps), 6) + " commands compared, max difference " +
              fmt(i.max_command_difference, 3) + " Nm, " +
              fmt(static_cast<double>(i.commands_not_fresh), 3) + " not computed with fresh pairs");
  r.check("services: lockstep complete (no state given up, >= 95 % recorded)",
          i.bridge_overruns == 0 && i.states_missing <= i.steps / 20,
          "bridge overruns " + fmt(static_cast<double>(i.bridge_overruns), 3) +
              ", states missing in the recording " + fmt(static_cast<double>(i.states_missing), 4));
}

}  // namespace tauguard::experiments

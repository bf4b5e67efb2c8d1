#pragma once
/// \file
/// One run of the whole system for an experiment, in either mode, seen cycle by cycle:
///
///  - inproc: apps/pipeline/inproc_pipeline.hpp (MuJoCo -> distance query -> controller
///    core -> bridge core, in one process);
///  - services: the real processes in lockstep on a private DDS domain, as `tauguard demo`
///    starts them (tauguard_sim_bridge --lockstep --steps N --wait-subscribers 3,
///    tauguard_collision_server, tauguard_controller --lockstep --scene --config), recorded
///    over DDS by a participant of this process (`recorder.*` reader profiles). After the run,
///    every recorded state is replayed through the controller library (distance query +
///    ControllerCore, Contacts::Fresh as the lockstep controller) to expose the law's internals
///    (activations, tau_sec, tau_sec,proj, per joint), which the messages do not carry; the
///    replayed command is compared with the command the controller process sent for that state
///    (RunInfo::max_command_difference), so the figures are those of the processes' run.
///
/// Brakes ("all other joints locked", RunSpec::locked_joints) and an initial joint velocity
/// (RunSpec::dq0) work in both modes: MujocoRobot::lockJoints in process, `tauguard_sim_bridge
/// --lock-joints ... --dq0 ...` as processes (robot_bridge/mujoco_robot.hpp says how).

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "collision_server/distance_query.hpp"
#include "controller/controller_core.hpp"
#include "apps/experiments/experiment_common.hpp"

namespace tauguard::experiments {

/// How the humanoid experiments run.
struct RunMode {
  bool services = false;   ///< false: inproc
  int domain = -1;         ///< DDS domain (services); -1: 150 + pid % 50
  std::string bin_dir;     ///< folder of the tauguard_* executables; "": next to this executable
  std::string log_dir;     ///< process logs; "": a temporary folder (removed unless the run failed)
  double timeout_s = 120;  ///< give up on the processes after this long
  /// DDS Security credentials (services; "" = off): the processes and the recorder (monitor
  /// identity). `tauguard experiment` resolves them (apps/launch/security_setup.hpp).
  std::string security_dir;
};

struct RunSpec {
  std::string robot = "justin19";  ///< collision_server::loadRobot form (name or *.collision.yaml)
  std::string scene;               ///< scene YAML (q0, trajectory)
  std::string controller;          ///< controller YAML
  double duration = 1.0;           ///< [s] of scene time
  std::string bridge_config;       ///< bridge YAML ("" = config/bridge.yaml)
  std::vector<std::string> locked_joints;  ///< brakes: these joints stay at the scene's q0 at rest
                                           ///< (MujocoRobot::lockJoints)
  std::vector<double> dq0;  ///< initial joint velocity (size nv; empty = at rest), e.g. a throw
};

/// What one cycle shows.
struct Cycle {
  std::uint64_t seq = 0;
  double t = 0;  ///< state time [s]
  const Eigen::VectorXd* q = nullptr;
  const Eigen::VectorXd* qd = nullptr;
  const controller::ControllerCore* controller = nullptr;  ///< law() and target() of this state
  const collision::DistanceReport* report = nullptr;
  int mujoco_contacts = -1;  ///< inproc: MuJoCo contacts this cycle; services: unknown (-1)
};

struct RunInfo {
  std::string mode;            ///< inproc | services
  long steps = 0;              ///< cycles the system ran
  long cycles_seen = 0;        ///< cycles passed to the callback
  long states_missing = 0;     ///< services: states the recorder did not receive (best effort)
  long commands_compared = 0;  ///< services: recorded commands compared with the replay
  double max_command_difference = 0;  ///< services: max |tau_process - tau_replay| [Nm]
  long commands_not_fresh = 0;  ///< services: commands not computed with the pairs of their state
  long bridge_overruns = -1;    ///< services: states the bridge gave up on (-1 unknown)
  long reports_short =
      0;  ///< cycles whose report did not reach max(d0, z2) of the law (pairs in the gap unseen)
  int domain = -1;
  double wall_s = 0;
};

/// Runs \p spec in \p mode and calls \p fn once per cycle, in order.
/// \throws std::runtime_error if a process fails or the run does not finish in time.
RunInfo runSystem(const RunSpec& spec, const RunMode& mode,
                  const std::function<void(const Cycle&)>& fn);

/// Checks of a services run (every recorded command = the replay, fresh pairs, few losses),
/// as ExperimentResult checks; nothing for inproc.
void checkRun(const RunInfo& info, ExperimentResult& r);

/// The config/experiments/<file> path.
std::string experimentConfig(const std::string& file);

}  // namespace tauguard::experiments

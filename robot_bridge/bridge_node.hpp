#pragma once
/// \file
/// The DDS side shared by sim_bridge and robot_bridge: argument parsing, the cycle loop
/// (real time or lockstep), joint_state / robot_description / latency_report publishing and
/// torque_command intake through the bridge core. The backend is a RobotInterface.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "robot_interface.hpp"
#include "services/dds/participant.hpp"
#include "services/model/model.hpp"
#include "services/node/node_runtime.hpp"

namespace tauguard::bridge {

struct BridgeNodeOptions {
  std::string process;          ///< "sim_bridge" or "robot_bridge"
  std::string robot;            ///< URDF
  std::string config;           ///< bridge YAML
  std::string collision_model;  ///< published in robot_description
  std::string log_level;
  std::vector<double> q0;  ///< initial posture (simulator only)
  bool lockstep = false;
  /// Real time: each state goes to the deferred partition's readers (the collision server)
  /// before the command wait, not after it (lockstep always does).
  bool deferred_state_early = false;
  long steps = -1;
  int wait_subscribers = 0;
  double stall_bound_s = 30;    ///< --wait-subscribers: the participant is recreated after this
  node::ProcessOptions common;  ///< DDS and real-time options
  /// Backend-specific options the caller parses: name -> value (e.g. --udp-port).
  std::vector<std::pair<std::string, std::string>> extra;
};

/// Parses the common bridge options; \p extra_options are backend options that take a value.
/// Returns -1 to go on, else the exit code (after --help or a usage error).
int parseBridgeArgs(int argc, char** argv, const std::string& process, const std::string& usage,
                    const std::string& backend_help, const std::vector<std::string>& extra_options,
                    BridgeNodeOptions& out);

/// Runs the bridge until SIGINT/SIGTERM or --steps. \p robot_paces: the backend's read()
/// blocks until the next state (a real robot), so the loop does not sleep.
/// \p make_robot builds the backend once the model is loaded. Returns the exit code.
int runBridge(
    const BridgeNodeOptions& options, bool robot_paces,
    const std::function<std::unique_ptr<RobotInterface>(const model::Model&)>& make_robot);

}  // namespace tauguard::bridge

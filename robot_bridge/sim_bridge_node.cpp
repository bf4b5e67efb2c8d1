// sim_bridge: the robot simulated in MuJoCo behind the bridge core, on DDS (DESIGN.md §1).
#include "robot_bridge/bridge_node.hpp"
#include "robot_bridge/mujoco_robot.hpp"
#include "robot_bridge/bridge_core.hpp"

int main(int argc, char** argv) {
  using namespace tauguard::bridge;
  BridgeNodeOptions o;
  const int rc = parseBridgeArgs(argc, argv, "sim_bridge",
                                 "usage: tauguard_sim_bridge --robot URDF [--q0 a,b,...] [--lockstep] [--steps N] [options]\n"
                                 "The robot simulated in MuJoCo (the same URDF the controller uses) at the bridge period.\n",
                                 "  --q0 a,b,...             initial joint positions (default: all zero)\n", {}, o);
  if (rc >= 0) return rc;
  return runBridge(o, false, [&](const tauguard::model::Model& model) {
    const BridgeConfig config = loadBridgeConfig(o.config);
    auto sim = std::make_unique<MujocoRobot>(o.robot, config.period);
    sim->configure(model);
    if (!o.q0.empty()) sim->setState(Eigen::Map<const Eigen::VectorXd>(o.q0.data(), model.nv), Eigen::VectorXd::Zero(model.nv));
    return std::unique_ptr<RobotInterface>(std::move(sim));
  });
}

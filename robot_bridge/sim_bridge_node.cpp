// sim_bridge: the robot simulated in MuJoCo behind the bridge core, on DDS (DESIGN.md §1).
#include <spdlog/spdlog.h>

#include <iostream>
#include <string>
#include <vector>

#include "robot_bridge/bridge_core.hpp"
#include "robot_bridge/bridge_node.hpp"
#include "robot_bridge/mujoco_robot.hpp"
#include "services/common/cli_args.hpp"

namespace {

using tauguard::UsageError;

/// Model joint indices selected by \p list: comma-separated joint names, or prefixes ending in
/// '*' ("right_arm_joint_*"). Every item must select at least one joint.
std::vector<int> selectJoints(const tauguard::model::Model& model, const std::string& list) {
  std::vector<bool> chosen(static_cast<std::size_t>(model.nv), false);
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = list.find(',', start);
    const std::string item =
        list.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (item.empty()) throw UsageError("--lock-joints: empty item in '" + list + "'");
    const bool prefix = item.back() == '*';
    const std::string key = prefix ? item.substr(0, item.size() - 1) : item;
    bool any = false;
    for (int k = 0; k < model.nv; ++k) {
      const std::string& name = model.joints[static_cast<std::size_t>(k)].name;
      if (prefix ? name.rfind(key, 0) == 0 : name == key)
        chosen[static_cast<std::size_t>(k)] = any = true;
    }
    if (!any) throw UsageError("--lock-joints: '" + item + "' matches no joint of " + model.name);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::vector<int> out;
  for (int k = 0; k < model.nv; ++k)
    if (chosen[static_cast<std::size_t>(k)]) out.push_back(k);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tauguard::bridge;
  BridgeNodeOptions o;
  const int rc = parseBridgeArgs(
      argc, argv, "sim_bridge",
      "usage: tauguard_sim_bridge --robot URDF [--q0 a,b,...] [--dq0 a,b,...] [--lock-joints LIST] "
      "[--lockstep] [--steps N] [options]\n"
      "The robot simulated in MuJoCo (the same URDF the controller uses) at the bridge period.\n",
      "  --q0 a,b,...             initial joint positions (default: all zero)\n"
      "  --dq0 a,b,...            initial joint velocities (default: all zero), e.g. a throw\n"
      "  --lock-joints LIST       brakes: joints held at their --q0 position at rest for the whole "
      "run; LIST is\n"
      "                           comma-separated joint names or prefixes ending in '*' "
      "(torso_*,right_arm_*).\n"
      "                           The free joints move with the braked robot's dynamics "
      "(mass-matrix block of\n"
      "                           the free joints: MuJoCo gives each locked DOF a 1e9 rotor "
      "inertia and puts it\n"
      "                           back exactly after every step; robot_bridge/mujoco_robot.hpp). "
      "Torques\n"
      "                           commanded to locked joints are taken by the brakes; the state "
      "reports them at\n"
      "                           q0 with zero velocity. The controller is not told.\n",
      {"--dq0", "--lock-joints"}, o);
  if (rc >= 0) return rc;
  std::vector<double> dq0;
  std::string lock_list;
  try {
    for (const auto& [name, value] : o.extra) {
      if (name == "--dq0")
        dq0 = tauguard::parseNumberList(value, name);
      else if (name == "--lock-joints")
        lock_list = value;
    }
  } catch (const std::exception& e) {
    std::cerr << "sim_bridge: " << e.what() << "\n";
    return 2;
  }
  return runBridge(o, false, [&](const tauguard::model::Model& model) {
    const BridgeConfig config = loadBridgeConfig(o.config);
    auto sim = std::make_unique<MujocoRobot>(o.robot, config.period);
    sim->configure(model);
    const int n = model.nv;
    if (!dq0.empty() && static_cast<int>(dq0.size()) != n)
      throw UsageError("--dq0: expected " + std::to_string(n) + " values, got " +
                       std::to_string(dq0.size()));
    const Eigen::VectorXd q =
        o.q0.empty() ? Eigen::VectorXd::Zero(n)
                     : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(o.q0.data(), n));
    const Eigen::VectorXd qd =
        dq0.empty() ? Eigen::VectorXd::Zero(n)
                    : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(dq0.data(), n));
    if (!lock_list.empty()) {
      const std::vector<int> locked = selectJoints(model, lock_list);
      for (const int k : locked)
        if (qd[k] != 0.0)
          throw UsageError("--dq0: joint " + model.joints[static_cast<std::size_t>(k)].name +
                           " is locked (--lock-joints) but has a velocity");
      sim->lockJoints(locked, q);
      std::string names;
      for (const int k : locked) {
        if (!names.empty()) names += ", ";
        names += model.joints[static_cast<std::size_t>(k)].name;
      }
      spdlog::info("brakes on {} joint(s): {}", locked.size(), names);
    }
    sim->setState(q, qd);
    return std::unique_ptr<RobotInterface>(std::move(sim));
  });
}

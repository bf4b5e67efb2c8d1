// robot_bridge: a real robot's joint-torque interface over UDP behind the bridge core, on DDS.
#include <cstdlib>
#include <iostream>

#include "robot_bridge/bridge_node.hpp"
#include "robot_bridge/udp_robot.hpp"

int main(int argc, char** argv) {
  using namespace tauguard::bridge;
  BridgeNodeOptions o;
  const int rc = parseBridgeArgs(
      argc, argv, "robot_bridge",
      "usage: tauguard_robot_bridge --robot URDF --udp-port P [--robot-address HOST:PORT] "
      "[options]\n"
      "Relays torques to a robot speaking the UDP joint-torque protocol (docs/udp_protocol.md);\n"
      "the robot paces the loop with its state packets.\n",
      "  --udp-bind HOST          address to listen on (default 127.0.0.1)\n"
      "  --udp-port P             port to listen on for state packets (required)\n"
      "  --robot-address H:P      where to send torques (default: the sender of the first state)\n"
      "  --udp-timeout S          give up waiting for a state after S seconds (default 0.1)\n",
      {"--udp-bind", "--udp-port", "--robot-address", "--udp-timeout"}, o);
  if (rc >= 0) return rc;
  std::string bind = "127.0.0.1", robot_host = "127.0.0.1";
  int port = -1, robot_port = 0;
  double timeout = 0.1;
  for (const auto& [k, v] : o.extra) {
    if (k == "--udp-bind")
      bind = v;
    else if (k == "--udp-port")
      port = std::atoi(v.c_str());
    else if (k == "--udp-timeout")
      timeout = std::atof(v.c_str());
    else if (k == "--robot-address") {
      const auto colon = v.rfind(':');
      if (colon == std::string::npos) {
        std::cerr << "robot_bridge: --robot-address must be HOST:PORT\n";
        return 2;
      }
      robot_host = v.substr(0, colon);
      robot_port = std::atoi(v.c_str() + colon + 1);
    }
  }
  if (port < 0 || port > 65535) {
    std::cerr << "robot_bridge: --udp-port P (0..65535) is required\n";
    return 2;
  }
  return runBridge(o, true, [&](const tauguard::model::Model&) {
    return std::unique_ptr<RobotInterface>(
        std::make_unique<UdpRobot>(bind, port, robot_host, robot_port, timeout));
  });
}

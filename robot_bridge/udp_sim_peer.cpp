// tauguard_udp_sim_peer: a MuJoCo-simulated robot that speaks the UDP joint-torque protocol
// from the robot's side (docs/udp_protocol.md). It stands in for real hardware behind
// robot_bridge in tests and demos. Like a robot with its brakes engaged, it does not move
// until the first torque packet arrives.
#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>

#include <chrono>
#include <stdexcept>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "robot_bridge/mujoco_robot.hpp"
#include "robot_bridge/udp_protocol.hpp"
#include "services/common/cli_args.hpp"
#include "services/model/urdf_loader.hpp"
#include "services/node/node_runtime.hpp"

using namespace tauguard;
using namespace tauguard::bridge;

namespace {
/// \p host as a dotted IPv4 address: itself if it is one, else its first IPv4 address (DNS,
/// /etc/hosts: a container's service name).
std::string ipv4Address(const std::string& host) {
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) == 1) return host;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  if (const int e = getaddrinfo(host.c_str(), nullptr, &hints, &found); e != 0 || !found)
    throw std::runtime_error("--bridge-address: cannot resolve '" + host + "': " + gai_strerror(e));
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
  freeaddrinfo(found);
  return text;
}
}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: tauguard_udp_sim_peer --robot URDF --bridge-address HOST:PORT [--port P] "
      "[--bind ADDR]\n"
      "                             [--lockstep] [--steps N] [--q0 a,b,...] [--period S]\n"
      "A MuJoCo robot speaking the UDP joint-torque protocol: sends a state packet per period to "
      "the\n"
      "bridge and applies the torque that answers it. --lockstep: each step waits for the torque\n"
      "answering the last state (re-sent every 50 ms).\n"
      "HOST: an IPv4 address or a host name (resolved once, at start). --bind: the local IPv4\n"
      "address to send from (default 127.0.0.1; 0.0.0.0 when the bridge is on another host or\n"
      "container).\n";
  std::string robot, bridge_host = "127.0.0.1", bind_host = "127.0.0.1";
  int bridge_port = -1, port = 0;
  bool lockstep = false;
  long steps = -1;
  double period = 0.001;
  std::vector<double> q0;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage;
        return 0;
      } else if (a == "--robot")
        robot = args.value();
      else if (a == "--bind")
        bind_host = args.value();
      else if (a == "--port")
        port = std::atoi(args.value().c_str());
      else if (a == "--lockstep")
        lockstep = true;
      else if (a == "--steps")
        steps = args.whole();
      else if (a == "--period")
        period = args.number();
      else if (a == "--q0")
        q0 = parseNumberList(args.value(), a);
      else if (a == "--bridge-address") {
        const std::string v = args.value();
        const auto colon = v.rfind(':');
        if (colon == std::string::npos) throw UsageError("--bridge-address must be HOST:PORT");
        bridge_host = v.substr(0, colon);
        bridge_port = std::atoi(v.c_str() + colon + 1);
      } else
        args.unknown();
    }
    if (robot.empty() || bridge_port <= 0)
      throw UsageError("--robot and --bridge-address are required");
  } catch (const std::exception& e) {
    std::cerr << "udp_sim_peer: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    const model::Model m = model::loadUrdfFile(robot);
    MujocoRobot sim(robot, period);
    sim.configure(m);
    const int n = m.nv;
    if (!q0.empty()) {
      if (static_cast<int>(q0.size()) != n)
        throw UsageError("--q0: expected " + std::to_string(n) + " values");
      sim.setState(Eigen::Map<const Eigen::VectorXd>(q0.data(), n), Eigen::VectorXd::Zero(n));
    }
    udp::Socket socket(bind_host.c_str(), port);
    socket.setPeer(ipv4Address(bridge_host).c_str(), bridge_port);
    std::uint8_t buf[udp::stateSize(udp::kMaxJoints) + 64];
    udp::State state;
    udp::Torque torque;
    state.n = n;
    Eigen::VectorXd q(n), qd(n), tm(n), tau = Eigen::VectorXd::Zero(n);
    bool have_torque = false;
    std::uint64_t invalid = 0;
    auto next_wake = std::chrono::steady_clock::now();
    for (std::uint64_t seq = 0;
         !node::stopRequested() && (steps < 0 || static_cast<long>(seq) < steps);) {
      sim.read(q, qd, tm);
      state.seq = seq;
      state.stamp_ns = node::monotonicNs();
      for (int k = 0; k < n; ++k)
        state.q[k] = q[k], state.dq[k] = qd[k], state.tau_measured[k] = tm[k];
      socket.send(buf, udp::encode(state, buf));
      bool answered = false;
      const std::int64_t wait_ns =
          lockstep ? 50'000'000 : static_cast<std::int64_t>(period * 0.8e9);
      const std::int64_t until = node::monotonicNs() + wait_ns;
      while (!answered) {
        const std::int64_t left = until - node::monotonicNs();
        if (left <= 0) break;
        const long size = socket.receive(buf, sizeof buf, left);
        if (size < 0) break;
        if (!udp::decode(buf, static_cast<std::size_t>(size), n, torque)) {
          ++invalid;
          continue;
        }
        for (int k = 0; k < n; ++k) tau[k] = torque.tau[k];
        have_torque = true;
        answered = torque.seq == seq;
      }
      if (lockstep && !answered) continue;  // re-send the same state
      if (!have_torque) continue;           // brakes on until the bridge speaks
      sim.write(tau);
      ++seq;
      if (!lockstep) {
        next_wake += std::chrono::nanoseconds(static_cast<std::int64_t>(period * 1e9));
        std::this_thread::sleep_until(next_wake);
      }
    }
    if (invalid) std::cerr << "udp_sim_peer: dropped " << invalid << " invalid packets\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "udp_sim_peer: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "udp_sim_peer: " << e.what() << "\n";
    return 1;
  }
}

#include "udp_robot.hpp"

#include <chrono>
#include <stdexcept>

namespace tauguard::bridge {

UdpRobot::UdpRobot(const std::string& bind_host, int bind_port, const std::string& robot_host,
                   int robot_port, double timeout_s)
    : socket_(bind_host.c_str(), bind_port),
      timeout_ns_(static_cast<std::int64_t>(timeout_s * 1e9)) {
  if (robot_port > 0) socket_.setPeer(robot_host.c_str(), robot_port);
}

void UdpRobot::configure(const model::Model& model) {
  if (model.nv > udp::kMaxJoints)
    throw std::runtime_error("udp: the protocol carries at most 64 joints");
  n_ = model.nv;
  torque_.n = n_;
}

bool UdpRobot::read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                    Eigen::Ref<Eigen::VectorXd> tau_measured) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::nanoseconds(timeout_ns_);
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          give_up - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return false;
    const long size = socket_.receive(buf_, sizeof buf_, left);
    if (size < 0) return false;
    udp::State incoming;
    if (!udp::decode(buf_, static_cast<std::size_t>(size), n_, incoming)) {
      ++invalid_;
      continue;
    }
    if (answered_ && incoming.seq == torque_.seq) {
      // The robot sends a state again: our torque was lost. Answer again, wait for the next.
      socket_.send(buf_, udp::encode(torque_, buf_));
      continue;
    }
    state_ = incoming;
    for (int k = 0; k < n_; ++k) {
      q[k] = state_.q[k];
      qd[k] = state_.dq[k];
      tau_measured[k] = state_.tau_measured[k];
    }
    return true;
  }
}

void UdpRobot::write(const Eigen::Ref<const Eigen::VectorXd>& tau) {
  torque_.seq = state_.seq;
  torque_.mode = mode_;
  for (int k = 0; k < n_; ++k) torque_.tau[k] = tau[k];
  const std::size_t size = udp::encode(torque_, buf_);
  socket_.send(buf_, size);
  answered_ = true;
}

}  // namespace tauguard::bridge

#pragma once
/// \file
/// RobotInterface over the UDP joint-torque protocol (udp_protocol.hpp): read() waits for the
/// robot's next StatePacket, write() answers it with a TorquePacket. The robot paces the loop.

#include <string>

#include "robot_interface.hpp"
#include "udp_protocol.hpp"

namespace tauguard::bridge {

class UdpRobot : public RobotInterface {
 public:
  /// Listens on bind_host:bind_port; sends to robot_host:robot_port (or, if robot_port is 0,
  /// to wherever the first state came from). \p timeout_s: read() gives up after it.
  UdpRobot(const std::string& bind_host, int bind_port, const std::string& robot_host,
           int robot_port, double timeout_s);
  void configure(const model::Model& model) override;
  bool read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
            Eigen::Ref<Eigen::VectorXd> tau_measured) override;
  void write(const Eigen::Ref<const Eigen::VectorXd>& tau) override;
  double time() const override { return static_cast<double>(state_.stamp_ns) * 1e-9; }
  void setMode(std::uint8_t mode) { mode_ = mode; }
  std::uint64_t packetsInvalid() const { return invalid_; }
  int port() const { return socket_.port(); }

 private:
  udp::Socket socket_;
  std::int64_t timeout_ns_;
  int n_ = 0;
  udp::State state_;
  udp::Torque torque_;
  std::uint8_t mode_ = 0;
  std::uint64_t invalid_ = 0;
  bool answered_ = false;
  std::uint8_t buf_[udp::stateSize(udp::kMaxJoints) + 64]{};
};

}  // namespace tauguard::bridge

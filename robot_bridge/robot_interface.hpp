#pragma once
/// \file
/// The hardware side of a bridge (ros2_control's hardware component, reduced): flat joint
/// arrays in the model's joint order, names resolved once in configure(). The bridge core
/// cannot tell which implementation it drives: MujocoRobot (simulator) or UdpRobot (a real
/// robot's joint-torque interface).

#include <Eigen/Core>

#include "services/model/model.hpp"

namespace tauguard::bridge {

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// Resolves the model's joints in the hardware; throws with the joint name on a mismatch.
  virtual void configure(const model::Model& model) = 0;
  /// Reads the current state. Returns false if no state is available (e.g. a UDP time-out).
  virtual bool read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                    Eigen::Ref<Eigen::VectorXd> tau_measured) = 0;
  /// Applies a torque for one control period (the simulator steps here).
  virtual void write(const Eigen::Ref<const Eigen::VectorXd>& tau) = 0;
  /// Simulated or hardware time [s].
  virtual double time() const = 0;
};

}  // namespace tauguard::bridge

#pragma once
/// \file
/// RobotInterface on MuJoCo: the same URDF the controller uses (mujoco_urdf.hpp), joint
/// torques through qfrc_applied, one mj_step per control period. The URDF's joint damping
/// and friction act as MuJoCo passive forces, as on a real robot.

#include <string>
#include <vector>

#include "mujoco_urdf.hpp"
#include "robot_interface.hpp"

namespace tauguard::bridge {

class MujocoRobot : public RobotInterface {
 public:
  MujocoRobot(const std::string& urdf_path, double period);
  void configure(const model::Model& model) override;
  bool read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd, Eigen::Ref<Eigen::VectorXd> tau_measured) override;
  void write(const Eigen::Ref<const Eigen::VectorXd>& tau) override;
  double time() const override { return data_->time; }

  /// Sets the state (model joint order), e.g. the initial posture.
  void setState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd);
  const mjModel* mjModelPtr() const { return model_.get(); }
  mjData* mjDataPtr() { return data_.get(); }
  /// Number of MuJoCo contacts between robot geoms after the last step (0 if geometry-free).
  int contacts() const { return data_->ncon; }

 private:
  sim::MujocoModelPtr model_;
  sim::MujocoDataPtr data_;
  std::vector<int> qadr_, dadr_;
  Eigen::VectorXd last_tau_;
};

}  // namespace tauguard::bridge

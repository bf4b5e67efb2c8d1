#pragma once
/// \file
/// RobotInterface on MuJoCo: the same URDF the controller uses (mujoco_urdf.hpp), joint
/// torques through qfrc_applied, one mj_step per control period. The URDF's joint damping
/// and friction act as MuJoCo passive forces, as on a real robot.
///
/// Brakes (lockJoints): the paper's Exp. #1 locks every joint but the left arm. A locked
/// joint is held at its lock position at rest and its commanded torque is taken by the
/// brake; the free joints then move with the braked robot's equations of motion
///   M_ff(q) q''_f + c_f(q, q'_f) + g_f(q) = tau_f   (q'_l = 0),
/// the free-free block M_ff of the mass matrix, not the whole robot's. How: MuJoCo gives
/// each locked DOF a rotor inertia (armature) of kLockArmature, so the whole-robot solve
/// M^-1 becomes M_ff^-1 on the free block to ~1e-9 relative and the locked joints' torques
/// and reactions no longer reach the free joints (M^-1 coupling ~1e-9); after every step
/// the locked joints are put back exactly at their lock position with zero velocity (they
/// moved ~1e-12 rad). Everything else (integrator, joint limits of the free joints, passive
/// forces) stays MuJoCo's.
///
/// Why not only the reset (what the experiments did first): MuJoCo then integrates the free
/// joints with (M^-1)_ff, the inverse of the Schur complement M_ff - M_fl M_ll^-1 M_lf (the
/// arm of a robot whose torso and other arm float), plus (M^-1)_fl times the locked joints'
/// torques (collision torques on the other arm, the swinging arm's reaction on the torso):
/// not the braked robot, and its kinetic energy is not conserved. Why not a stiff PD: its
/// spring stores and returns energy, its damper dissipates it, and at 1 ms only moderate
/// stiffnesses are stable. The controller knows nothing of the brakes, as on the robot.

#include <string>
#include <vector>

#include "services/mujoco/mujoco_urdf.hpp"
#include "robot_interface.hpp"

namespace tauguard::bridge {

class MujocoRobot : public RobotInterface {
 public:
  /// Rotor inertia MuJoCo gives a locked DOF [kg m^2 | kg].
  static constexpr double kLockArmature = 1e9;

  MujocoRobot(const std::string& urdf_path, double period);
  /// Resolves the model's joints by name. Brakes set before stay on (same model).
  void configure(const model::Model& model) override;
  bool read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
            Eigen::Ref<Eigen::VectorXd> tau_measured) override;
  void write(const Eigen::Ref<const Eigen::VectorXd>& tau) override;
  double time() const override { return data_->time; }

  /// Sets the state (model joint order), e.g. the initial posture. Locked joints stay at
  /// their lock position at rest whatever \p q and \p qd say for them.
  void setState(const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qd);
  /// Brakes on the joints \p joints (model indices, after configure()), held at q_lock[k]
  /// (size nv; entries of free joints unused) from now on, at rest. Replaces earlier locks;
  /// an empty list releases every brake. \throws std::invalid_argument on a bad index or size.
  void lockJoints(const std::vector<int>& joints, const Eigen::Ref<const Eigen::VectorXd>& q_lock);
  const std::vector<int>& lockedJoints() const { return locked_; }
  const mjModel* mjModelPtr() const { return model_.get(); }
  mjData* mjDataPtr() { return data_.get(); }
  /// Number of MuJoCo contacts between robot geoms after the last step (0 if geometry-free).
  int contacts() const { return data_->ncon; }

 private:
  void holdLocked();

  sim::MujocoModelPtr model_;
  sim::MujocoDataPtr data_;
  std::vector<int> qadr_, dadr_;
  std::vector<double>
      dof_armature0_;  ///< MuJoCo's own armature per MuJoCo DOF (restored on release)
  std::vector<int> locked_;
  Eigen::VectorXd q_lock_;
  Eigen::VectorXd last_tau_;
};

}  // namespace tauguard::bridge

#include "mujoco_robot.hpp"

#include <stdexcept>

namespace tauguard::bridge {

MujocoRobot::MujocoRobot(const std::string& urdf_path, double period) {
  sim::MujocoUrdfOptions opt;
  opt.timestep = period;
  opt.strip_geometry =
      true;  // contact-free: self-collision is the controller's job; distances are checked in tests
  model_ = sim::loadMujocoFromUrdf(urdf_path, opt);
  data_.reset(mj_makeData(model_.get()));
  dof_armature0_.assign(model_->dof_armature, model_->dof_armature + model_->nv);
}

void MujocoRobot::configure(const model::Model& model) {
  qadr_.resize(model.nv);
  dadr_.resize(model.nv);
  for (int k = 0; k < model.nv; ++k) {
    const int id = mj_name2id(model_.get(), mjOBJ_JOINT, model.joints[k].name.c_str());
    if (id < 0)
      throw std::runtime_error("MuJoCo model has no joint '" + model.joints[k].name + "'");
    qadr_[k] = model_->jnt_qposadr[id];
    dadr_[k] = model_->jnt_dofadr[id];
  }
  if (model_->nv != model.nv)
    throw std::runtime_error("MuJoCo has " + std::to_string(model_->nv) + " DOF, the model " +
                             std::to_string(model.nv));
  last_tau_ = Eigen::VectorXd::Zero(model.nv);
  for (const int k : locked_)
    if (k >= model.nv)
      throw std::runtime_error("MujocoRobot: a locked joint index is outside the configured model");
  mj_forward(model_.get(), data_.get());
}

bool MujocoRobot::read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                       Eigen::Ref<Eigen::VectorXd> tau_measured) {
  for (std::size_t k = 0; k < qadr_.size(); ++k) {
    q[static_cast<Eigen::Index>(k)] = data_->qpos[qadr_[k]];
    qd[static_cast<Eigen::Index>(k)] = data_->qvel[dadr_[k]];
  }
  tau_measured = last_tau_;
  return true;
}

void MujocoRobot::write(const Eigen::Ref<const Eigen::VectorXd>& tau) {
  for (std::size_t k = 0; k < dadr_.size(); ++k)
    data_->qfrc_applied[dadr_[k]] = tau[static_cast<Eigen::Index>(k)];
  last_tau_ = tau;
  mj_step(model_.get(), data_.get());
  holdLocked();
}

void MujocoRobot::holdLocked() {
  for (const int k : locked_) {
    data_->qpos[qadr_[static_cast<std::size_t>(k)]] = q_lock_[k];
    data_->qvel[dadr_[static_cast<std::size_t>(k)]] = 0.0;
  }
}

void MujocoRobot::setState(const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& qd) {
  for (std::size_t k = 0; k < qadr_.size(); ++k) {
    data_->qpos[qadr_[k]] = q[static_cast<Eigen::Index>(k)];
    data_->qvel[dadr_[k]] = qd[static_cast<Eigen::Index>(k)];
  }
  holdLocked();
  mj_forward(model_.get(), data_.get());
}

void MujocoRobot::lockJoints(const std::vector<int>& joints,
                             const Eigen::Ref<const Eigen::VectorXd>& q_lock) {
  const int n = static_cast<int>(qadr_.size());
  if (q_lock.size() != n)
    throw std::invalid_argument("lockJoints: q_lock has " + std::to_string(q_lock.size()) +
                                " entries, expected " + std::to_string(n));
  for (const int k : joints)
    if (k < 0 || k >= n)
      throw std::invalid_argument("lockJoints: joint index " + std::to_string(k) + " out of range");
  for (int i = 0; i < model_->nv; ++i)
    model_->dof_armature[i] = dof_armature0_[static_cast<std::size_t>(i)];
  locked_ = joints;
  q_lock_ = q_lock;
  for (const int k : locked_)
    model_->dof_armature[dadr_[static_cast<std::size_t>(k)]] = kLockArmature;
  holdLocked();
  mj_forward(model_.get(), data_.get());
}

}  // namespace tauguard::bridge

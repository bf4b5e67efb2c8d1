#include "controller_core.hpp"

#include <limits>
#include <stdexcept>

#include "services/model/kinematics.hpp"

namespace tauguard::controller {
namespace {
Config lockedConfig(Config c) {
  c.cartesian.enabled = false;
  c.posture.enabled = false;
  return c;
}
}  // namespace

ControllerCore::ControllerCore(const model::Model& model, const Config& config, const Scene* scene, double period, double lock_damping)
    : model_(model),
      config_(config),
      locked_config_(lockedConfig(config)),
      data_(model, config_),
      locked_data_(model, locked_config_),
      scene_(scene),
      period_(period),
      lock_damping_(lock_damping),
      q_posture_(Eigen::VectorXd::Zero(model.nv)),
      tau_(Eigen::VectorXd::Zero(model.nv)) {
  shifted_.reserve(static_cast<std::size_t>(config.max_pairs));
  if (scene && !scene->q0.empty()) q_posture_ = Eigen::Map<const Eigen::VectorXd>(scene->q0.data(), model.nv);
}

const Eigen::VectorXd& ControllerCore::compute(std::uint64_t seq, const Eigen::Ref<const Eigen::VectorXd>& q,
                                               const Eigen::Ref<const Eigen::VectorXd>& qd, Contacts contacts, const ContactReport& report) {
  if (!started_) {
    // Anchor the scene at the first state: the TCP's initial pose, the posture to hold.
    started_ = true;
    first_seq_ = seq;
    model::Data kin(model_);  // set-up only
    model::forwardKinematics(model_, kin, q);
    if (config_.cartesian.enabled) {
      const model::SE3 X = model::linkPlacement(model_, kin, data_.tcp_link);
      target_.p = X.p;
      target_.R = X.R;
      if (scene_) trajectory_.emplace(*scene_, X.p, X.R);
    }
    if (!scene_ || scene_->q0.empty()) q_posture_ = q;
  }
  scene_time_ = static_cast<double>(seq - first_seq_) * period_;
  if (trajectory_) target_ = trajectory_->at(scene_time_);
  else if (have_external_) target_ = external_target_;

  // Pairs reported only up to less than the law's reach would enter with a force: not usable.
  if (contacts != Contacts::None && !reportCoversLaw(report)) contacts = Contacts::None;
  contacts_ = contacts;
  min_distance_ = std::numeric_limits<double>::infinity();
  Targets targets;
  targets.cartesian = target_;
  targets.q_posture = &q_posture_;
  if (contacts == Contacts::None) {
    tau_ = step(model_, locked_config_, locked_data_, q, qd, {}, targets);
    tau_.noalias() -= lock_damping_ * qd;
    return tau_;
  }
  const int n = std::min<int>(static_cast<int>(report.pairs.size()), config_.max_pairs);
  const double shift = report.overflow > 0 ? std::max(0.0, report.reporting_distance - report.cutoff_distance) : 0.0;
  shifted_.resize(static_cast<std::size_t>(n));  // within the reserved capacity: no allocation
  for (int i = 0; i < n; ++i) {
    shifted_[static_cast<std::size_t>(i)] = report.pairs[static_cast<std::size_t>(i)];
    shifted_[static_cast<std::size_t>(i)].distance += shift;
    min_distance_ = std::min(min_distance_, report.pairs[static_cast<std::size_t>(i)].distance);
  }
  tau_ = step(model_, config_, data_, q, qd, std::span<const ContactPair>(shifted_.data(), shifted_.size()), targets);
  return tau_;
}

}  // namespace tauguard::controller

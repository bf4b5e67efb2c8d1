#include "bridge_core.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "services/config/config_reader.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::bridge {

BridgeConfig loadBridgeConfig(const std::string& path) {
  const ConfigFile file = ConfigFile::load(path);
  ConfigMap top = file.root().map();
  ConfigMap b = top.requireSection("bridge");
  BridgeConfig c;
  c.period = b.number("period", c.period, positive);
  c.watchdog_cycles = b.integer("watchdog_cycles", c.watchdog_cycles, 1, 1000);
  c.max_command_age_cycles = b.integer("max_command_age_cycles", c.max_command_age_cycles, 0, 1000);
  c.ramp_time = b.number("ramp_time", c.ramp_time, positive);
  c.torque_rate_limit = b.number("torque_rate_limit", c.torque_rate_limit, positive);
  c.safe_damping = b.number("safe_damping", c.safe_damping, nonNegative);
  c.lockstep_timeout = b.number("lockstep_timeout", c.lockstep_timeout, positive);
  if (const std::optional<ConfigValue> budget = b.find("command_budget")) {
    c.command_budget = budget->number(nonNegative);
    if (c.command_budget >= c.period)
      budget->fail("must be shorter than bridge.period (" + std::to_string(c.period) + " s)");
  } else if (c.command_budget >= c.period) {
    b.fail("bridge.command_budget (default " + std::to_string(c.command_budget) +
           " s) must be shorter than bridge.period (" + std::to_string(c.period) +
           " s): give command_budget");
  }
  if (const std::optional<ConfigValue> within = b.find("deferred_state_within")) {
    c.deferred_state_within = within->number(nonNegative);
    if (c.deferred_state_within > c.command_budget)
      within->fail("must not exceed bridge.command_budget (" + std::to_string(c.command_budget) +
                   " s): the state is written at the wait's end at the latest");
  } else if (c.deferred_state_within > c.command_budget) {
    c.deferred_state_within = c.command_budget;  // the default within a shorter budget
  }
  b.finish();
  top.finish();
  return c;
}

const char* modeName(BridgeMode m) {
  switch (m) {
    case BridgeMode::Running:
      return "running";
    case BridgeMode::Safe:
      return "safe";
    case BridgeMode::Ramping:
      return "ramping";
  }
  return "?";
}

BridgeCore::BridgeCore(const model::Model& model, const BridgeConfig& config)
    : model_(model),
      config_(config),
      data_(model),
      effort_(model.nv),
      tau_cmd_(Eigen::VectorXd::Zero(model.nv)),
      tau_safe_(Eigen::VectorXd::Zero(model.nv)),
      tau_target_(Eigen::VectorXd::Zero(model.nv)),
      tau_out_(Eigen::VectorXd::Zero(model.nv)) {
  for (int k = 0; k < model.nv; ++k) {
    effort_[k] = model.joints[k].effort_limit;
    if (!(effort_[k] > 0))
      throw std::invalid_argument(
          model.source + ": <joint name=\"" + model.joints[k].name +
          "\"> <limit effort>: the bridge saturates torques to the effort limit and needs one > 0");
  }
  if (!(config.period > 0) || !(config.torque_rate_limit > 0) || !(config.ramp_time > 0) ||
      config.watchdog_cycles < 1)
    throw std::invalid_argument(
        "bridge config: period, torque_rate_limit and ramp_time must be > 0, watchdog_cycles >= 1");
}

CommandCheck BridgeCore::check(std::uint32_t n, const double* tau) const {
  if (static_cast<int>(n) != model_.nv) return CommandCheck::WrongSize;
  for (int k = 0; k < model_.nv; ++k)
    if (!std::isfinite(tau[k])) return CommandCheck::NotFinite;
  for (int k = 0; k < model_.nv; ++k)
    if (std::abs(tau[k]) > effort_[k] * (1.0 + kEffortTolerance)) return CommandCheck::AboveEffort;
  return CommandCheck::Ok;
}

Answer BridgeCore::offerAnswer(std::uint64_t session, std::uint64_t answered_seq, std::uint32_t n,
                               const double* tau) {
  if (const CommandCheck c = check(n, tau); c != CommandCheck::Ok) {
    ++invalid_;
    above_effort_ += c == CommandCheck::AboveEffort;
    return Answer::Invalid;
  }
  if (session != session_ || answered_seq > current_seq_) {
    ++foreign_;  // a previous bridge's state (a restart), or one ahead of this cycle
    return Answer::Foreign;
  }
  if (!offerCommand(answered_seq, n, tau)) return Answer::Stale;
  return answered_seq == current_seq_ ? Answer::Current : Answer::Older;
}

bool BridgeCore::offerCommand(std::uint64_t answered_seq, std::uint32_t n, const double* tau) {
  if (const CommandCheck c = check(n, tau); c != CommandCheck::Ok) {
    ++invalid_;
    above_effort_ += c == CommandCheck::AboveEffort;
    return false;
  }
  if (answered_seq + static_cast<std::uint64_t>(config_.max_command_age_cycles) < current_seq_ ||
      answered_seq > current_seq_) {
    ++stale_;  // answers a state that is too old, or one this bridge never sent (another run)
    return false;
  }
  for (int k = 0; k < model_.nv; ++k) tau_cmd_[k] = tau[k];
  command_seq_ = answered_seq;
  fresh_ = true;
  have_command_ = true;
  return true;
}

const Eigen::VectorXd& BridgeCore::update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                          const Eigen::Ref<const Eigen::VectorXd>& qd) {
  // Safe torque: gravity compensation plus joint damping.
  model::forwardKinematics(model_, data_, q);
  model::computeGravity(model_, data_);
  tau_safe_ = data_.g - config_.safe_damping * qd;

  if (fresh_)
    missed_ = 0;
  else
    ++missed_;
  miss_runs_.cycle(fresh_);
  fresh_ = false;

  switch (mode_) {
    case BridgeMode::Running:
      if (missed_ >= config_.watchdog_cycles) {
        mode_ = BridgeMode::Safe;
        ++trips_;
      }
      break;
    case BridgeMode::Safe:
      if (have_command_ && missed_ == 0) {
        mode_ = BridgeMode::Ramping;
        ramp_s_ = 0.0;
      }
      break;
    case BridgeMode::Ramping:
      if (missed_ >= config_.watchdog_cycles) {
        mode_ = BridgeMode::Safe;
        ++trips_;
      } else {
        ramp_s_ += config_.period / config_.ramp_time;
        if (ramp_s_ >= 1.0) mode_ = BridgeMode::Running;
      }
      break;
  }

  safe_cycles_ += mode_ == BridgeMode::Safe && have_command_;
  if (mode_ == BridgeMode::Running) {
    tau_target_ = tau_cmd_;
  } else if (mode_ == BridgeMode::Safe) {
    tau_target_ = tau_safe_;
  } else {
    const double s = std::min(ramp_s_, 1.0);
    const double w = s * s * (3.0 - 2.0 * s);  // C1 ramp: zero slope at both ends
    tau_target_ = (1.0 - w) * tau_safe_ + w * tau_cmd_;
  }

  // Saturation to the effort limits, then the rate limit against the last applied torque.
  bool saturated = false, limited = false;
  const double max_step = config_.torque_rate_limit * config_.period;
  for (int k = 0; k < model_.nv; ++k) {
    double t = tau_target_[k];
    if (t > effort_[k]) t = effort_[k], saturated = true;
    if (t < -effort_[k]) t = -effort_[k], saturated = true;
    if (started_) {
      const double d = t - tau_out_[k];
      if (d > max_step) t = tau_out_[k] + max_step, limited = true;
      if (d < -max_step) t = tau_out_[k] - max_step, limited = true;
    }
    tau_out_[k] = t;
  }
  if (!started_) {
    // First cycle: there is no previous torque; start from the safe torque itself.
    started_ = true;
  }
  saturated_ += saturated;
  rate_limited_ += limited;
  return tau_out_;
}

}  // namespace tauguard::bridge

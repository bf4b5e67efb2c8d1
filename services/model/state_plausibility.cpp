#include "state_plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tauguard::model {

StatePlausibility::StatePlausibility(const Model& model, StatePlausibilityOptions options)
    : model_(model),
      options_(options),
      lower_(model.nv),
      upper_(model.nv),
      max_rate_(model.nv),
      reference_(Eigen::VectorXd::Zero(model.nv)) {
  if (!(options.jitter >= 0) || !(options.position_margin >= 0) || !(options.velocity_factor > 0) ||
      !(options.jump_margin >= 0))
    throw std::invalid_argument(
        "state plausibility: the velocity factor must be > 0, jitter and margins >= 0");
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < model.nv; ++k) {
    const JointInfo& j = model.joints[static_cast<std::size_t>(k)];
    const bool limited =
        !j.continuous && std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower < j.upper;
    lower_[k] = limited ? j.lower - options.position_margin : -inf;
    upper_[k] = limited ? j.upper + options.position_margin : inf;
    max_rate_[k] = j.velocity_limit > 0 ? options.velocity_factor * j.velocity_limit : inf;
  }
}

StateCheck StatePlausibility::check(std::uint64_t session, const double* q, std::int64_t stamp_ns,
                                    std::int64_t received_ns) {
  for (int k = 0; k < model_.nv; ++k)
    if (!(q[k] >= lower_[k] && q[k] <= upper_[k])) {
      ++outside_limits_;
      return StateCheck::OutsideLimits;
    }
  if (have_reference_ && session == session_) {
    const std::int64_t by_stamp = stamp_ns > reference_stamp_ns_ ? stamp_ns - reference_stamp_ns_
                                                                 : reference_stamp_ns_ - stamp_ns;
    const std::int64_t by_clock = std::max<std::int64_t>(0, received_ns - reference_received_ns_);
    const double dt = static_cast<double>(std::min(by_stamp, by_clock)) * 1e-9 + options_.jitter;
    for (int k = 0; k < model_.nv; ++k)
      if (std::abs(q[k] - reference_[k]) > max_rate_[k] * dt + options_.jump_margin) {
        ++too_fast_;
        return StateCheck::TooFast;
      }
  }
  session_ = session;
  reference_stamp_ns_ = stamp_ns;
  reference_received_ns_ = received_ns;
  for (int k = 0; k < model_.nv; ++k) reference_[k] = q[k];
  have_reference_ = true;
  return StateCheck::Ok;
}

}  // namespace tauguard::model

#pragma once
/// \file
/// Whether a joint state can be the robot's (issue 13 §3): its positions within the URDF's joint
/// limits up to a margin, and no faster change since the last accepted state of the same bridge
/// session than the joint velocity limits allow. A spoofed joint_state with a real header and a
/// shifted q (answered by the genuine controller, it put the hands together) fails the second
/// test; one far outside the limits fails the first. Pure: no DDS, no allocation after
/// construction.
///
/// The jump test: for the last accepted state p and a state s of one session, |q_k(s) - q_k(p)| <=
/// velocity_factor * v_max,k * dt + jump_margin (v_max,k the URDF's <limit velocity>; a joint
/// without one is not checked), dt = min(|stamp_s - stamp_p|, received_s - received_p) + jitter:
/// the bridge's stamps, capped by the receiver's own clock, so a spoofed state cannot buy itself
/// time with a stamp (or seq) far ahead. In lockstep the stamps are wall-clock time, longer than
/// the simulated time between states: the bound is looser there, never tighter. The velocity
/// factor leaves room for a
/// simulated robot pushed beyond the drives' limits (the real drives cap it); a rejected state
/// is not a reference, so a genuine state after it is compared over the longer time.

#include <Eigen/Core>

#include <cstdint>

#include "services/model/model.hpp"

namespace tauguard::model {

struct StatePlausibilityOptions {
  double jitter = 0.001;          ///< added to the time between two states [s] (a period)
  double position_margin = 0.05;  ///< beyond the joint limits [rad | m]
  double velocity_factor = 1.5;   ///< of the URDF velocity limits
  double jump_margin = 1e-3;      ///< added to each jump bound (sensor noise) [rad | m]
};

enum class StateCheck : std::uint8_t {
  Ok,
  OutsideLimits,  ///< a position beyond its limit by more than the margin
  TooFast,        ///< a position changed faster than its velocity limit allows
};

class StatePlausibility {
 public:
  /// \throws std::invalid_argument for a negative jitter or margin, a non-positive factor.
  StatePlausibility(const Model& model, StatePlausibilityOptions options = {});

  /// Checks positions \p q (model.nv of them) of a state of bridge session \p session, stamped
  /// \p stamp_ns by the bridge and received at \p received_ns (the receiver's monotonic clock);
  /// an accepted state becomes the reference of its session (a new session starts without
  /// one). Counted by kind.
  StateCheck check(std::uint64_t session, const double* q, std::int64_t stamp_ns,
                   std::int64_t received_ns);

  std::uint64_t outsideLimits() const { return outside_limits_; }
  std::uint64_t tooFast() const { return too_fast_; }
  const StatePlausibilityOptions& options() const { return options_; }

 private:
  const Model& model_;
  StatePlausibilityOptions options_;
  Eigen::VectorXd lower_, upper_, max_rate_, reference_;
  std::uint64_t session_ = 0;
  std::int64_t reference_stamp_ns_ = 0, reference_received_ns_ = 0;
  bool have_reference_ = false;
  std::uint64_t outside_limits_ = 0, too_fast_ = 0;
};

}  // namespace tauguard::model

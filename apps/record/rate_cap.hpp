#pragma once
/// \file
/// A rate cap on a stream of samples: slots 1/rate apart; a sample is taken when its time
/// reached the next slot (up to a quarter period early, so a source at the cap's own rate is not
/// thinned by its jitter), and the slot then moves on by 1/rate, so over any span the mean rate
/// never exceeds the cap (n samples taken span at least (n - 1 - 1/4) / rate). After a pause
/// longer than a period the schedule restarts at the next sample, and also when the time goes
/// back by more than a second (a source's clock, another host's, a restarted writer's): a clock
/// step must not silence the stream until the old schedule is reached. rate 0: every sample.
/// Used by tauguard_viz (per client and channel) and `tauguard record --max-rate`.

#include <cstdint>

namespace tauguard::record {

class RateCap {
 public:
  explicit RateCap(double rate_hz = 0)
      : gap_ns_(rate_hz > 0 ? static_cast<std::uint64_t>(1e9 / rate_hz) : 0) {}
  bool capped() const { return gap_ns_ != 0; }
  /// Whether the sample at \p t_ns [ns, a monotonic clock] is taken; if so, the slot moves on.
  bool take(std::uint64_t t_ns) {
    if (!gap_ns_) return true;
    constexpr std::uint64_t kStepBack = 1000000000ull;  // [ns]
    if (started_ && t_ns + gap_ns_ + kStepBack < next_ns_) started_ = false;
    if (started_ && t_ns + gap_ns_ / 4 < next_ns_) return false;
    next_ns_ = started_ ? next_ns_ + gap_ns_ : t_ns + gap_ns_;
    if (next_ns_ <= t_ns) next_ns_ = t_ns + gap_ns_;
    started_ = true;
    return true;
  }
  /// The earliest time a sample can be taken (0: the next one is).
  std::uint64_t earliest() const {
    if (!gap_ns_ || !started_) return 0;
    return next_ns_ > gap_ns_ / 4 ? next_ns_ - gap_ns_ / 4 : 0;
  }

 private:
  std::uint64_t gap_ns_;
  std::uint64_t next_ns_ = 0;
  bool started_ = false;
};

}  // namespace tauguard::record

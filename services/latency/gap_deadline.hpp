#pragma once
/// \file
/// A DDS deadline checked by the application instead of by Fast DDS: the control streams'
/// deadline (config/dds_profiles.xml, profiles "deadline.<topic>") is not given to Fast DDS,
/// whose deadline timers are restarted by every sample written and received and wake its event
/// thread each time: measured on the 2-core machine, that doubled the ping-pong's round trip
/// (docs/latency.md). Here each sample's time is compared with the previous one's; a gap of
/// g > period counts floor(g / period) missed deadlines, as many as Fast DDS's timer would have
/// fired during it. The difference: a stream that stops for good is counted when (if) it
/// resumes, not while it is silent (the monitor shows a silent process on its own).

#include <atomic>
#include <cstdint>

namespace tauguard::latency {

class GapDeadline {
 public:
  /// \p period_ns <= 0: no deadline, nothing is counted.
  explicit GapDeadline(std::int64_t period_ns = 0) : period_ns_(period_ns) {}
  /// Set before the first sample (the endpoint's constructor).
  void setPeriod(std::int64_t period_ns) { period_ns_ = period_ns; }
  /// A sample written or received at \p now_ns (a monotonic clock), from one thread at a time.
  /// Allocates nothing.
  void observe(std::int64_t now_ns) {
    if (period_ns_ > 0 && last_ns_ >= 0 && now_ns - last_ns_ > period_ns_)
      missed_.fetch_add(static_cast<std::uint64_t>((now_ns - last_ns_) / period_ns_),
                        std::memory_order_relaxed);
    last_ns_ = now_ns;
  }
  /// Readable from any thread.
  std::uint64_t missed() const { return missed_.load(std::memory_order_relaxed); }
  std::int64_t periodNs() const { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t last_ns_ = -1;
  std::atomic<std::uint64_t> missed_{0};
};

}  // namespace tauguard::latency

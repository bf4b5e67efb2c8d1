#pragma once
/// \file
/// Latency bookkeeping without allocation in the loop: a histogram of 1 µs bins up to
/// 20 ms (exact quantiles at that resolution), overflow counted, the maximum kept exactly.

#include <array>
#include <cstdint>
#include <string>

namespace tauguard::latency {

class LatencyHistogram {
 public:
  static constexpr int kBinNs = 1000;  ///< bin width: 1 µs
  static constexpr int kBins = 20000;  ///< 0 .. 20 ms

  void record(std::int64_t ns);
  void reset();
  std::uint64_t count() const { return count_; }
  std::uint64_t overflow() const { return overflow_; }
  /// The p-quantile (0 < p <= 1) in µs, at 1 µs resolution (upper edge of the bin);
  /// samples beyond 20 ms count as the maximum. 0 when empty.
  double quantileUs(double p) const;
  double maxUs() const { return static_cast<double>(max_ns_) * 1e-3; }
  double meanUs() const {
    return count_ ? static_cast<double>(sum_ns_) * 1e-3 / static_cast<double>(count_) : 0.0;
  }
  /// Number of samples above \p us (at 1 us resolution).
  std::uint64_t countAbove(double us) const;
  /// Adds another histogram's samples into this one.
  void merge(const LatencyHistogram& other);

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0, overflow_ = 0;
  std::int64_t max_ns_ = 0, sum_ns_ = 0;
};

/// Named stages of one process (e.g. "step", "e2e"), fixed capacity.
class StageLatencies {
 public:
  static constexpr int kMaxStages = 8;
  /// Registers a stage at set-up; returns its index. A cumulative stage covers the whole run
  /// (reset() leaves it alone). \throws std::length_error past kMaxStages.
  int addStage(const std::string& name, bool cumulative = false);
  void record(int stage, std::int64_t ns) { stages_[stage].record(ns); }
  int size() const { return n_; }
  const std::string& name(int stage) const { return names_[stage]; }
  const LatencyHistogram& histogram(int stage) const { return stages_[stage]; }
  void reset();

 private:
  std::array<LatencyHistogram, kMaxStages> stages_{};
  std::array<std::string, kMaxStages> names_{};
  std::array<bool, kMaxStages> cumulative_{};
  int n_ = 0;
};

}  // namespace tauguard::latency

#include "latency_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tauguard::latency {

void LatencyHistogram::record(std::int64_t ns) {
  if (ns < 0) ns = 0;
  ++count_;
  sum_ns_ += ns;
  max_ns_ = std::max(max_ns_, ns);
  const std::int64_t bin = ns / kBinNs;
  if (bin >= kBins)
    ++overflow_;
  else
    ++bins_[static_cast<std::size_t>(bin)];
}

void LatencyHistogram::reset() {
  bins_.fill(0);
  count_ = overflow_ = 0;
  max_ns_ = sum_ns_ = 0;
}

double LatencyHistogram::quantileUs(double p) const {
  if (count_ == 0) return 0.0;
  const auto rank =
      static_cast<std::uint64_t>(std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= std::max<std::uint64_t>(rank, 1))
      return std::min(static_cast<double>(b + 1) * kBinNs * 1e-3, maxUs());
  }
  return maxUs();
}

void LatencyHistogram::merge(const LatencyHistogram& other) {
  for (int b = 0; b < kBins; ++b)
    bins_[static_cast<std::size_t>(b)] += other.bins_[static_cast<std::size_t>(b)];
  count_ += other.count_;
  overflow_ += other.overflow_;
  sum_ns_ += other.sum_ns_;
  max_ns_ = std::max(max_ns_, other.max_ns_);
}

std::uint64_t LatencyHistogram::countAbove(double us) const {
  const auto first = static_cast<std::int64_t>(
      std::floor(us * 1e3 / kBinNs));  // bins entirely above us start after this one
  std::uint64_t n = overflow_;
  for (std::int64_t b = std::max<std::int64_t>(first + 1, 0); b < kBins; ++b)
    n += bins_[static_cast<std::size_t>(b)];
  return n;
}

int StageLatencies::addStage(const std::string& stage_name, bool cumulative) {
  if (n_ >= kMaxStages)
    throw std::length_error("at most " + std::to_string(kMaxStages) + " latency stages");
  names_[static_cast<std::size_t>(n_)] = stage_name;
  cumulative_[static_cast<std::size_t>(n_)] = cumulative;
  return n_++;
}

void StageLatencies::reset() {
  for (int s = 0; s < n_; ++s)
    if (!cumulative_[static_cast<std::size_t>(s)]) stages_[static_cast<std::size_t>(s)].reset();
}

}  // namespace tauguard::latency

#include "round_trip.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tauguard::bench {

void PingCycles::begin(std::uint64_t k) {
  if (open_) end();
  k_ = k;
  fresh_ = own_ = false;
  open_ = true;
}

bool PingCycles::answer(std::uint64_t seq, std::int64_t rtt_ns, bool in_budget) {
  if (!open_ || seq > k_) return false;  // no ping of that number was sent yet: not an answer
  rtt_.record(rtt_ns);
  ++answered_;
  if (seq + static_cast<std::uint64_t>(max_age_) >= k_) fresh_ = true;  // BridgeCore::offerCommand
  if (seq == k_ && in_budget) {
    own_ = true;
    return true;
  }
  return false;
}

void PingCycles::end() {
  if (!open_) return;
  open_ = false;
  ++cycles_;
  on_time_ += own_;
  watchdog_.cycle(fresh_);
  late_.cycle(own_);
}

int blockCount(double duration_s, double block_s) {
  if (!(duration_s > 0) || !(block_s > 0) || !std::isfinite(duration_s) || !std::isfinite(block_s))
    throw std::invalid_argument("the duration and the block length must be > 0");
  return std::max(1, static_cast<int>(std::lround(duration_s / (2.0 * block_s))));
}

double median(std::vector<double> v) {
  if (v.empty()) throw std::invalid_argument("median of no values");
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  if (v.size() % 2) return v[m];
  const double hi = v[m];
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m));
  return 0.5 * (lo + hi);
}

double perMinute(std::uint64_t trips, std::uint64_t cycles, double period_s) {
  if (cycles == 0) return 0.0;
  return static_cast<double>(trips) * 60.0 / (static_cast<double>(cycles) * period_s);
}

BridgeWatchdog parseBridgeWatchdog(const std::string& log) {
  const std::string key = "watchdog trips ";
  const std::size_t at = log.rfind(key);
  if (at == std::string::npos) throw std::invalid_argument("the bridge's log has no watchdog line");
  const std::size_t eol = log.find('\n', at);
  const std::string line = log.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
  std::istringstream s(line);
  std::string w[6];
  BridgeWatchdog b;
  s >> w[0] >> w[1] >> b.trips >> w[2] >> w[3] >> b.safe_cycles >> w[4] >> w[5];
  const std::size_t runs = line.find("miss runs: ");
  if (!s || w[2] != "safe-torque" || w[3] != "cycles" || runs == std::string::npos)
    throw std::invalid_argument("the bridge's watchdog line is not understood: '" + line + "'");
  b.runs = latency::MissRuns::parse(line.substr(runs + 11));
  if (b.runs.trips(1) < b.trips)
    throw std::invalid_argument("the bridge's watchdog line has more trips than runs: '" + line +
                                "'");
  return b;
}

BridgeE2e parseBridgeE2e(const std::string& log) {
  const std::size_t at = log.rfind("e2e_all count ");
  if (at == std::string::npos) throw std::invalid_argument("the bridge's log has no e2e_all line");
  const std::size_t eol = log.find('\n', at);
  const std::string line = log.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
  std::istringstream s(line);
  std::string w[8];
  BridgeE2e e;
  s >> w[0] >> w[1] >> e.count >> w[2] >> e.p50_us >> w[3] >> e.p99_us >> w[4] >> e.max_us >>
      w[5] >> e.over_1ms >> w[6] >> e.cycles >> w[7] >> e.overruns;
  if (!s || w[1] != "count" || w[2] != "p50_us" || w[3] != "p99_us" || w[4] != "max_us" ||
      w[5] != "over_1ms" || w[6] != "cycles" || w[7] != "overruns")
    throw std::invalid_argument("the bridge's e2e_all line is not understood: '" + line + "'");
  return e;
}

double medianRatio(const std::vector<BlockFigures>& blocks, double (BlockFigures::*ratio)() const) {
  std::vector<double> r;
  r.reserve(blocks.size());
  for (const BlockFigures& b : blocks) r.push_back((b.*ratio)());
  return median(std::move(r));
}

}  // namespace tauguard::bench

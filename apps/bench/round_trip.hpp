#pragma once
/// \file
/// The pure parts of the latency benchmark (docs/latency.md): the ping-pong's cycle seen as the
/// bridge sees its own (which answer is on time, which cycle is fresh for the watchdog), the
/// alternating blocks of `bench latency`, and the ratios with their median.

#include <cstdint>
#include <string>
#include <vector>

#include "services/latency/latency_histogram.hpp"
#include "services/latency/watchdog_runs.hpp"

namespace tauguard::bench {

/// One side of the ping-pong run as a bridge cycle: cycle k sends ping k and waits up to the
/// command budget for its answer. As in BridgeCore, a cycle is fresh for the watchdog when any
/// answer to a ping of the last max_age cycles (k - max_age .. k) arrives in it; the round trip
/// of k is on time when k's own answer arrives within the budget, and lost when it never comes
/// while k is still recent enough to count (it may arrive in a later cycle, then it is late).
class PingCycles {
 public:
  explicit PingCycles(int max_age_cycles) : max_age_(max_age_cycles) {}
  /// Starts cycle \p k (ping k was just sent).
  void begin(std::uint64_t k);
  /// An answer to ping \p seq with round trip \p rtt_ns arrived during the current cycle's wait
  /// (\p in_budget: before the budget ran out). Returns true when it is the current cycle's own
  /// answer on time: the wait is over.
  bool answer(std::uint64_t seq, std::int64_t rtt_ns, bool in_budget);
  /// Ends the current cycle (budget over or answered).
  void end();

  const latency::LatencyHistogram& roundTrips() const { return rtt_; }  ///< every answer's
  const latency::MissRuns& watchdog() const { return watchdog_; }  ///< the bridge's freshness rule
  const latency::MissRuns& late() const { return late_; }  ///< runs of round trips late or lost
  std::uint64_t cycles() const { return cycles_; }
  std::uint64_t onTime() const { return on_time_; }
  std::uint64_t answered() const { return answered_; }  ///< answers received, late ones too

 private:
  int max_age_;
  std::uint64_t k_ = 0, cycles_ = 0, on_time_ = 0, answered_ = 0;
  bool fresh_ = false, own_ = false, open_ = false;
  latency::LatencyHistogram rtt_;
  latency::MissRuns watchdog_, late_;
};

/// `bench latency --duration D --block B`: round(D / 2B) blocks (at least 1), each B seconds of
/// the Fast DDS ping-pong and B seconds of the pipeline (plus B s of the bare UDP ping-pong).
/// \throws std::invalid_argument unless D > 0 and 0 < B.
int blockCount(double duration_s, double block_s);

/// The median (mean of the two middle values for an even count). \throws on an empty list.
double median(std::vector<double> values);

/// Trips per minute of \p trips in \p cycles control cycles of \p period_s.
double perMinute(std::uint64_t trips, std::uint64_t cycles, double period_s);

/// The bridge's watchdog at the end of its run, from the line it logs at exit
/// ("watchdog trips T safe-torque cycles S miss runs: cycles C missed M runs L:N ...").
struct BridgeWatchdog {
  std::uint64_t trips = 0, safe_cycles = 0;
  latency::MissRuns runs;
};
/// The last such line in \p log (a bridge's log). \throws std::invalid_argument without one or
/// on a malformed one.
BridgeWatchdog parseBridgeWatchdog(const std::string& log);

/// The bridge's whole-run end-to-end latency from its exit line ("e2e_all count N p50_us X
/// p99_us Y max_us Z over_1ms K cycles C overruns O"). \throws std::invalid_argument.
struct BridgeE2e {
  double p50_us = 0, p99_us = 0, max_us = 0;
  std::uint64_t count = 0, over_1ms = 0, cycles = 0, overruns = 0;
};
BridgeE2e parseBridgeE2e(const std::string& log);

/// One block's figures and its ratios.
struct BlockFigures {
  double udp_p50 = 0, udp_p99 = 0;  ///< bare UDP round trip [µs]
  double dds_p50 = 0, dds_p99 = 0;  ///< Fast DDS round trip [µs]
  double e2e_p50 = 0, e2e_p99 = 0;  ///< pipeline, state stamped -> command at the bridge [µs]
  double dds_over_udp_p50() const { return dds_p50 / udp_p50; }
  double e2e_over_dds_p50() const { return e2e_p50 / dds_p50; }
  double e2e_over_dds_p99() const { return e2e_p99 / dds_p99; }
};

/// The median over blocks of one ratio.
double medianRatio(const std::vector<BlockFigures>& blocks, double (BlockFigures::*ratio)() const);

}  // namespace tauguard::bench

#pragma once
/// \file
/// The bridge's watchdog seen from its input: runs of consecutive control cycles without a
/// fresh command, counted by length. The bridge (robot_bridge/bridge_core.hpp) trips into safe
/// torque when `watchdog_cycles` consecutive cycles had no fresh valid command, once per such
/// run, and not before its first command (it starts in safe torque). So from one run's
/// histogram the trips for every watchdog_cycles W follow: the runs of length >= W. The bridge
/// logs this histogram at exit, the latency ping-pong keeps one for the transport alone, and
/// `soak` / `bench latency` turn them into trips per minute (docs/latency.md).

#include <array>
#include <cstdint>
#include <string>

namespace tauguard::latency {

class MissRuns {
 public:
  /// Runs up to this length are counted exactly; longer ones in the last bin.
  static constexpr int kMaxLength = 64;

  /// One control cycle: \p fresh when a fresh command arrived in it. Cycles before the first
  /// fresh one are not counted (the bridge starts in safe torque). Allocates nothing.
  void cycle(bool fresh);
  /// Watchdog trips with \p watchdog_cycles (1 ..  kMaxLength): runs of at least that many
  /// consecutive missed cycles, the one still open included (the bridge trips as the count
  /// reaches W, not when the run ends).
  std::uint64_t trips(int watchdog_cycles) const;
  /// Closed runs of exactly \p length (the last bin: kMaxLength or longer).
  std::uint64_t runs(int length) const { return runs_[static_cast<std::size_t>(length)]; }
  std::uint64_t cycles() const { return cycles_; }  ///< counted cycles (from the first fresh one)
  std::uint64_t missed() const { return missed_; }  ///< counted cycles without a fresh command
  int openRun() const { return open_; }

  /// Adds \p other's runs (its open run closed) and cycles to this one's (blocks of one run).
  void merge(const MissRuns& other);

  /// "cycles C missed M runs L:N L:N ..." (only non-zero lengths; the open run closed), one
  /// line, for logs; parse() reads it back.
  std::string format() const;
  /// \throws std::invalid_argument naming what is wrong.
  static MissRuns parse(const std::string& text);

 private:
  std::array<std::uint64_t, kMaxLength + 1> runs_{};
  std::uint64_t cycles_ = 0, missed_ = 0;
  int open_ = 0;
  bool started_ = false;
};

}  // namespace tauguard::latency

#pragma once
/// \file
/// What every tauguard process does the same way: stop on SIGINT/SIGTERM, monotonic time,
/// spdlog set-up, absolute-deadline loop timing, and the 1 Hz latency_report.

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/dds/endpoints.hpp"
#include "services/latency/latency_histogram.hpp"
#include "services/node/realtime.hpp"

namespace tauguard::node {

/// The option groups every tauguard process takes: DDS (domain, profiles, security) and real
/// time (priority, locked memory, CPUs), each also from the environment.
struct ProcessOptions {
  dds::DdsOptions dds;
  RealtimeOptions realtime;
};
/// Consumes both groups from argv (the rest stays for the process's own options).
/// \throws std::invalid_argument on a bad value.
ProcessOptions processOptions(int& argc, char** argv);
/// Help text of both groups.
std::string processOptionsHelp();

/// Installs SIGINT/SIGTERM handlers that set the stop flag (async-signal-safe).
void installStopHandlers();
bool stopRequested();
void requestStop();

/// Monotonic clock [ns] (steady_clock); the bridge stamps states with it.
inline std::int64_t monotonicNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// spdlog: "[time] [process] [level] message" on stderr; level from --log-level or
/// TAUGUARD_LOG_LEVEL (trace, debug, info, warn, error), default info.
void setupLogging(const std::string& process, const std::string& level);

/// Writes a ready file for a launcher that polls it (`--ready-file`: the monitor, the obstacle
/// source): \p text into FILE.tmp, renamed into place whole.
/// \throws std::runtime_error when it cannot be written.
void writeReadyFile(const std::string& path, const std::string& text);

/// Counters a process reports besides its stage latencies.
struct ReportCounters {
  std::uint64_t deadline_missed_requested = 0, deadline_missed_offered = 0;
  std::uint64_t samples_invalid = 0, samples_received = 0, samples_lost = 0;
  std::uint64_t samples_foreign = 0;  ///< valid, but answering another bridge session's state
  std::uint64_t cycles = 0, overruns = 0;
  std::uint8_t mode = 0;
  std::uint64_t obstacles_overspeed = 0;  ///< controller: obstacles over max_obstacle_speed
  std::uint64_t observer_copies_dropped = 0;  ///< observer_copy.hpp: a full ring, all streams
};

/// Publishes latency_report once per second from the loop that owns the stages (no extra
/// thread, so no locking); resets the stage histograms after each report (each report
/// covers the last interval).
class LatencyReporter {
 public:
  LatencyReporter(dds::Participant& participant, const std::string& process,
                  double interval_s = 1.0);
  /// Publishes if the interval has passed. Returns true if it published.
  bool maybePublish(std::int64_t now_ns, latency::StageLatencies& stages,
                    const ReportCounters& counters);
  /// Publishes now (e.g. the last report at shutdown) and waits briefly until it is sent.
  void publishNow(std::int64_t now_ns, latency::StageLatencies& stages,
                  const ReportCounters& counters);
  /// A pinned control stream (dds::Reader::pinStatus): each report carries the intruder fields
  /// of every watched stream, and the alarm is logged with it (at most a line per stream a
  /// second): new drops with the newest intruder's participant name and writer GUID, a change of
  /// the accepted writer, two candidates at once (none trusted), the legitimate writer gone.
  void watch(std::function<dds::PinStatus()> status);

 private:
  struct Watched {
    std::function<dds::PinStatus()> status;
    dds::PinStatus last;
    bool reported = false;
    bool answering_without_writer = false;  ///< logged once when it begins
  };
  void alarm(Watched& w, const dds::PinStatus& now, double interval_s);
  std::vector<Watched> watched_;
  dds::Writer<msg::LatencyReport, msg::LatencyReportPubSubType> writer_;
  std::string process_;
  std::int64_t interval_ns_, start_ns_, next_ns_;
  std::uint64_t last_cycles_ = 0;  ///< the cycles of the previous report
  msg::LatencyReport report_;
};

}  // namespace tauguard::node

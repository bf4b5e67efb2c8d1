#pragma once
/// \file
/// Records what a running tauguard system publishes, for the commands that run it (demo,
/// experiments) and the multi-process tests: every sample of the control streams on
/// deep, non-data-sharing readers (the recorder.* profiles), taken on a thread of its own.
///
/// Samples are grouped by bridge session (StateStamp::bridge_id): a restarted bridge counts
/// seq from 0 again, so seq alone does not name a state. Within a session the first sample
/// of each seq is kept (lockstep re-sends the same state). Samples that are not the system's
/// (NaN/Inf, wrong joint count: what a foreign participant may inject) are counted, not kept.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/dds/endpoints.hpp"

namespace tauguard::node {

/// Which streams to record (a long run without states and commands keeps only the reports).
struct RecordedStreams {
  bool joint_state = true;
  bool contact_pairs = false;
  bool torque_command = true;
  bool controller_status = false;
  bool latency_report = true;
  /// Every `obstacles` set with its receipt time (RecordedObstacleSet), and the receipt time of
  /// every state (RecordedSession::state_received_ns): what a run's independent obstacle
  /// distance is computed from (the newest set received before each state).
  bool obstacles = false;
  /// joint_state, contact_pairs, torque_command and controller_status from the observers'
  /// copies (services/dds/observer_copy.hpp: the same samples, up to 10 ms later, and no send
  /// added to the loop) instead of the loop's own writers: the demo's recorder. The tests and
  /// experiments record the loop's traffic itself.
  bool from_observer_copies = false;
};

/// One `obstacles` sample as the recorder received it.
struct RecordedObstacleSet {
  std::int64_t received_ns = 0;  ///< this process's monotonic clock (node::monotonicNs) at take
  msg::ObstacleSet set;
};

/// What one bridge session published, and what answered it.
struct RecordedSession {
  std::uint64_t bridge_id = 0;
  std::map<std::uint64_t, msg::JointState> states;
  std::map<std::uint64_t, msg::ContactPairs> pairs;
  std::map<std::uint64_t, msg::TorqueCommand> commands;
  std::map<std::uint64_t, msg::ControllerStatus> statuses;
  /// Receipt time of each state (RecordedStreams::obstacles only), the clock of
  /// RecordedObstacleSet::received_ns.
  std::map<std::uint64_t, std::int64_t> state_received_ns;
};

class SystemRecorder {
 public:
  /// Subscribes on \p participant (which must outlive the recorder) and starts recording.
  /// \p joints: the robot's joint count; states and commands of another size are rejected.
  SystemRecorder(dds::Participant& participant, std::uint32_t joints, RecordedStreams streams = {});
  ~SystemRecorder();
  SystemRecorder(const SystemRecorder&) = delete;
  SystemRecorder& operator=(const SystemRecorder&) = delete;

  // Snapshots, copied under the lock.
  /// Every session seen, in the order their first sample arrived.
  std::vector<RecordedSession> sessions();
  /// The newest session (empty before the first sample).
  RecordedSession newest();
  std::map<std::uint64_t, msg::JointState> states() { return newest().states; }
  std::map<std::uint64_t, msg::ContactPairs> pairs() { return newest().pairs; }
  std::map<std::uint64_t, msg::TorqueCommand> commands() { return newest().commands; }
  std::map<std::uint64_t, msg::ControllerStatus> statuses() { return newest().statuses; }
  /// The latest latency_report of each process, and when it arrived (steady clock).
  std::map<std::string, msg::LatencyReport> reports();
  std::map<std::string, std::chrono::steady_clock::time_point> reportTimes();
  /// Every latency_report received, in arrival order (1 Hz per process: small).
  std::vector<msg::LatencyReport> reportHistory();
  /// The `obstacles` sets received (RecordedStreams::obstacles), in arrival order, from the
  /// \p from-th on (a caller that keeps up copies only the new ones).
  std::vector<RecordedObstacleSet> obstacleSets(std::size_t from = 0);
  /// obstacles writers matched (the sources discovered).
  int obstacleWriters() const { return obstacles_ ? obstacles_->matched() : 0; }
  /// latency_report writers matched (one per reporting process discovered).
  int reportWriters() const { return reports_reader_ ? reports_reader_->matched() : 0; }
  /// Waits until \p n latency_report writers are matched: the reporting processes were discovered.
  bool waitForReportWriters(int n, std::chrono::milliseconds timeout) {
    return reports_reader_ && reports_reader_->waitForMatched(n, timeout);
  }

  /// Waits until the joint_state reader (when recorded) matched \p n writers: the bridges.
  bool waitForStateWriters(int n, std::chrono::milliseconds timeout) {
    return states_ && states_->waitForMatched(n, timeout);
  }

  /// The writer pins of the recorded control streams (an intruder's samples are counted there,
  /// not recorded): "joint_state", "contact_pairs", "torque_command"; empty if not recorded.
  dds::PinStatus pinStatus(const std::string& topic) const {
    if (topic == "joint_state" && states_) return states_->pinStatus();
    if (topic == "contact_pairs" && pairs_) return pairs_->pinStatus();
    if (topic == "torque_command" && commands_) return commands_->pinStatus();
    return {};
  }
  std::uint64_t rejectedStates() const { return rejected_states_.load(); }
  std::uint64_t rejectedCommands() const { return rejected_commands_.load(); }
  /// Highest seq of the newest session's states (0 before any).
  std::uint64_t newestState();

  /// Waits until the contact_pairs and torque_command readers (those recorded) each matched a
  /// writer: a discovery wait before a run starts.
  bool waitForWriters(std::chrono::milliseconds timeout);
  /// Waits until the newest session has a state with seq >= \p seq.
  bool waitForState(std::uint64_t seq, std::chrono::milliseconds timeout);
  /// Waits until \p pred(sessions) holds; \p pred sees the recorder's data under its lock
  /// (const std::vector<RecordedSession>&) and must not block.
  template <typename Pred>
  bool waitFor(Pred pred, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      return pred(static_cast<const std::vector<RecordedSession>&>(sessions_));
    });
  }
  /// Waits until \p pred(sessions, reports) holds (both under the lock; \p pred must not block),
  /// reports being the latest of each process.
  template <typename Pred>
  bool waitForAll(Pred pred, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      return pred(static_cast<const std::vector<RecordedSession>&>(sessions_),
                  static_cast<const std::map<std::string, msg::LatencyReport>&>(reports_));
    });
  }
  /// Waits until a latency_report of \p process arrives at or after \p after (steady clock).
  bool waitForReportAfter(const std::string& process, std::chrono::steady_clock::time_point after,
                          std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      const auto it = report_times_.find(process);
      return it != report_times_.end() && it->second >= after;
    });
  }
  /// Calls \p fn(sessions) under the lock (a look without copying everything); \p fn must not
  /// block.
  template <typename Fn>
  auto inspect(Fn fn) {
    std::lock_guard<std::mutex> lock(mutex_);
    return fn(static_cast<const std::vector<RecordedSession>&>(sessions_));
  }
  /// Waits until the newest session's commands satisfy \p pred.
  template <typename Pred>
  bool waitForCommands(Pred pred, std::chrono::milliseconds timeout) {
    return waitFor(
        [&](const std::vector<RecordedSession>& s) {
          return !s.empty() && pred(s.back().commands);
        },
        timeout);
  }
  /// Waits until \p process has published a latency report with \p pred(report) true.
  template <typename Pred>
  bool waitForReport(const std::string& process, Pred pred, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      auto it = reports_.find(process);
      return it != reports_.end() && pred(it->second);
    });
  }

 private:
  void run();
  RecordedSession& session(std::uint64_t bridge_id);
  bool systemSample(const std::array<double, 64>& values, std::uint32_t n) const;

  std::uint32_t joints_;
  std::unique_ptr<dds::Reader<msg::JointState, msg::JointStatePubSubType>> states_;
  std::unique_ptr<dds::Reader<msg::ContactPairs, msg::ContactPairsPubSubType>> pairs_;
  std::unique_ptr<dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType>> commands_;
  std::unique_ptr<dds::Reader<msg::ControllerStatus, msg::ControllerStatusPubSubType>> statuses_;
  std::unique_ptr<dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType>> reports_reader_;
  std::unique_ptr<dds::Reader<msg::ObstacleSet, msg::ObstacleSetPubSubType>> obstacles_;
  std::mutex mutex_;
  std::vector<RecordedObstacleSet> obstacle_sets_;
  std::condition_variable cv_;
  std::vector<RecordedSession> sessions_;
  std::map<std::string, msg::LatencyReport> reports_;
  std::map<std::string, std::chrono::steady_clock::time_point> report_times_;
  std::vector<msg::LatencyReport> report_history_;
  std::atomic<std::uint64_t> rejected_states_{0}, rejected_commands_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace tauguard::node

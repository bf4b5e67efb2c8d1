#pragma once
/// \file
/// The one launcher of a tauguard system (demo, soak, bench latency, the experiments and the
/// multi-process tests): a description of the processes to start (program, arguments, DDS
/// domain and security, real-time options, log folder, a command prefix such as
/// `ip netns exec NS`), started in dependency order; discovery awaited on matched endpoints
/// (never a sleep); the run lasts until the driver (the bridge) ends, a duration passes or a
/// stop is requested; a process that died is named with its exit code and the tail of its log;
/// everything is stopped in reverse order and the logs are kept.
///
/// Two levels: Launcher starts and stops single processes (the fault tests kill and restart
/// them); runSystem() is the whole "start, wait for discovery, run, stop" sequence, waiting
/// on the SystemRecorder's condition variable.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "apps/launch/system_recorder.hpp"
#include "services/dds/stall_recovery.hpp"
#include "services/node/process.hpp"

namespace tauguard::launch {

/// One process of the system.
struct ProcessSpec {
  std::string name;     ///< its name: messages, the log file <log_name or name>.log, prefixes
  std::string program;  ///< tauguard_<program> in the launcher's bin folder ("" = name), or an
                        ///< absolute path
  std::vector<std::string> args;  ///< its own arguments
  bool dds = true;        ///< takes the DDS options: --domain N (and --security DIR) are appended
  bool realtime = false;  ///< takes the system's real-time options (appended)
  bool reports_latency = true;  ///< publishes latency_report: runSystem() awaits its discovery
  std::string log_name;         ///< "" = name
};

/// tauguard_<name> with \p args (a DDS process that reports latency).
inline ProcessSpec service(std::string name, std::vector<std::string> args, bool realtime = false) {
  ProcessSpec s;
  s.name = std::move(name);
  s.args = std::move(args);
  s.realtime = realtime;
  return s;
}
/// \p s as a process that publishes no latency_report (monitor, ping-pong): its discovery is not
/// awaited.
inline ProcessSpec silent(ProcessSpec s) {
  s.reports_latency = false;
  return s;
}

struct SystemOptions {
  int domain = 0;       ///< DDS domain of every process
  std::string bin_dir;  ///< folder of the tauguard_* programs; "" = next to this executable
  std::string log_dir;  ///< process logs; "" = a fresh folder in the temporary directory
  std::string
      security_dir;  ///< DDS Security credentials ("" = none): --security DIR to every DDS process
  std::vector<std::string>
      realtime_args;  ///< real-time options for the processes with ProcessSpec::realtime
  /// Command words put in front of a process's command line, by process name (first word an
  /// absolute path), e.g. {"/usr/sbin/ip", "netns", "exec", "NS"}.
  std::map<std::string, std::vector<std::string>> prefixes;
  std::chrono::milliseconds stop_timeout{10000};  ///< SIGINT, then SIGKILL after this long
};

/// How a process ended, with what a reader needs to find out why.
struct ProcessExit {
  std::string name;
  int code = -1;     ///< exit status, 128 + signal if killed
  std::string log;   ///< its log file
  std::string tail;  ///< the last lines of the log
  /// "NAME exited with code C (log FILE):\n<tail>"
  std::string describe() const;
};

class Launcher {
 public:
  explicit Launcher(SystemOptions options);
  /// Stops what still runs, in reverse start order. The logs stay.
  ~Launcher();
  Launcher(const Launcher&) = delete;
  Launcher& operator=(const Launcher&) = delete;

  /// Starts \p spec; returns its index. \throws std::runtime_error if the program is missing
  /// or cannot be started.
  std::size_t start(const ProcessSpec& spec);
  /// From now on, processes named \p name start under \p words (SystemOptions::prefixes).
  void prefix(const std::string& name, std::vector<std::string> words) {
    options_.prefixes[name] = std::move(words);
  }
  std::size_t size() const { return children_.size(); }
  node::ChildProcess& child(std::size_t i) { return children_.at(i); }
  const ProcessSpec& spec(std::size_t i) const { return specs_.at(i); }
  /// Sends \p signal (then SIGKILL after the stop timeout); returns the exit code.
  int stop(std::size_t i, int signal);
  bool waitExit(std::size_t i, std::chrono::milliseconds timeout) {
    return node::waitProcess(children_.at(i), timeout);
  }
  /// Stops every process still running, in reverse start order (SIGINT); returns those whose
  /// exit code was not 0 (including those that had ended before).
  std::vector<ProcessExit> stopAll();
  /// The first process, other than \p except, that has ended on its own since it started.
  std::optional<ProcessExit> died(std::optional<std::size_t> except = std::nullopt);
  ProcessExit exitOf(std::size_t i) const;

  int domain() const { return options_.domain; }
  const std::string& logDir() const { return log_dir_; }
  std::string logPath(std::size_t i) const;
  /// A file in the log folder.
  std::string path(const std::string& file) const;
  /// The last \p lines lines of process i's log.
  std::string logTail(std::size_t i, int lines = 15) const;

 private:
  SystemOptions options_;
  std::string bin_dir_, log_dir_;
  std::vector<ProcessSpec> specs_;
  std::vector<node::ChildProcess> children_;
  std::vector<bool> stopped_;  ///< stopped by the launcher (not died)
};

/// A run: the services (started in this order, each after those it depends on), then the
/// driver, whose end ends the run (the bridge after --steps).
struct RunPlan {
  std::vector<ProcessSpec> services;
  ProcessSpec driver;
  std::chrono::milliseconds discovery_timeout{
      60000};  ///< the services' latency_report writers discovered within this
  /// Obstacle sources among the services (they publish no latency_report): the discovery also
  /// waits until the recorder matched this many `obstacles` writers, so that a recorder whose
  /// handshake with a source stalled is recreated before the driver starts, like one whose
  /// handshake with a reporting service did.
  int obstacle_sources = 0;
  /// After the discovery wait, before the driver starts: the run waits (up to
  /// discovery_timeout, checked every 100 ms) until this is true, e.g. until a service that
  /// publishes no latency_report says it sees the others (the demo's monitor: its
  /// --ready-file). Not a failure when it stays false: a warning naming \p ready_what, and the
  /// driver starts. Empty: no wait.
  std::function<bool()> ready;
  std::string ready_what;
  /// > 0: the run gives up after this long (wall clock, from the driver's first recorded state;
  /// before it, discovery_timeout + max_wall_s from the driver's start).
  double max_wall_s = 0;
  /// > 0: the run ends (driver stopped with SIGINT) this long after the driver's start.
  double duration_s = 0;
  std::chrono::milliseconds tick{1000};  ///< on_tick period
  /// The last state the driver publishes (its --steps - 1); once it ended, runSystem waits (up
  /// to settle_timeout) until the recorder has it and its command: the last samples in flight.
  std::optional<std::uint64_t> last_state;
  std::chrono::milliseconds settle_timeout{2000};
};

struct RunOutcome {
  enum class End {
    DriverFinished,
    DurationReached,
    StopRequested,
    TimedOut,
    ProcessDied,
    DiscoveryFailed
  };
  End end = End::DriverFinished;
  int driver_code = -1;
  std::optional<ProcessExit> died;       ///< End::ProcessDied: which, how
  std::vector<ProcessExit> failed_stop;  ///< processes that did not end with code 0 when stopped
  double wall_s = 0;                     ///< from the first start to the end of the stop
  /// The driver finished (code 0) or the duration was reached, and every process stopped with code
  /// 0.
  bool ok() const;
  /// One paragraph saying how the run ended and which process failed (with its log tail).
  std::string describe() const;
};

/// The discovery wait of a run: true when the recorder matched \p reporting latency_report
/// writers within \p timeout; \p abort() (called at least every 100 ms) is true when the run
/// must end now (a process died, a stop was requested): the wait then returns false.
using DiscoveryWait = std::function<bool(int reporting, std::chrono::milliseconds timeout,
                                         const std::function<bool()>& abort)>;

/// Starts \p plan's services, waits (\p discover) until the recorder discovered their
/// latency_report writers (those with reports_latency), waits for plan.ready, starts the driver,
/// then blocks on the recorder's condition variable until the driver ends, the duration passes,
/// node::stopRequested(), the wall limit, or a process dies; calls \p on_tick every plan.tick
/// while running; waits for the last samples (plan.last_state, the driver's final latency
/// report) and stops all in reverse order. \p recorder() gives the recorder (after the
/// discovery wait, which may have recreated it); it must record latency_report.
RunOutcome runSystem(Launcher& launcher, const std::function<node::SystemRecorder&()>& recorder,
                     const DiscoveryWait& discover, const RunPlan& plan,
                     const std::function<void()>& on_tick = {});

/// runSystem with a recorder whose participant is never recreated (insecure tests of the
/// launcher itself; a secured run uses the overload below).
RunOutcome runSystem(Launcher& launcher, node::SystemRecorder& recorder, const RunPlan& plan,
                     const std::function<void()>& on_tick = {});

/// The DDS options of a run's own recorder on \p domain: the configured profiles and, with
/// \p security_dir (empty: none), the `monitor` identity, which reads every topic and publishes
/// nothing.
dds::DdsOptions recorderOptions(int domain, const std::string& security_dir);

/// A run's recorder on a participant of its own (the Parts of the stall-recovering runSystem).
struct RecorderParts {
  RecorderParts(const dds::DdsOptions& options, const std::string& name, std::uint32_t n_joints,
                const node::RecordedStreams& streams = {})
      : participant(options, name), recorder(participant, n_joints, streams) {}
  dds::Participant participant;
  node::SystemRecorder recorder;
};

/// runSystem with stall recovery: when the services' latency_report writers have not matched
/// within the policy's bound (a stalled DDS Security handshake, docs/security.md), the
/// recorder's participant and everything on it (\p parts: a Parts with a member
/// `node::SystemRecorder recorder`) are recreated (services/dds/stall_recovery.hpp, reported).
/// Take the recorder from \p parts anew after the run.
template <typename Parts>
RunOutcome runSystem(Launcher& launcher, dds::Recreatable<Parts>& parts, const RunPlan& plan,
                     const std::function<void()>& on_tick = {}) {
  return runSystem(
      launcher, [&]() -> node::SystemRecorder& { return parts.get().recorder; },
      [&](int reporting, std::chrono::milliseconds timeout, const std::function<bool()>& abort) {
        bool aborted = false;
        const bool matched = parts.waitMatched(
            std::to_string(reporting) + " latency_report writer(s) of the services" +
                (plan.obstacle_sources > 0
                     ? " and " + std::to_string(plan.obstacle_sources) + " obstacles writer(s)"
                     : std::string()),
            [&](Parts& p, std::chrono::milliseconds wait) {
              const auto until = std::chrono::steady_clock::now() + wait;
              for (;;) {
                const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                    until - std::chrono::steady_clock::now());
                if (p.recorder.waitForReportWriters(reporting,
                                                    std::clamp(left, std::chrono::milliseconds(0),
                                                               std::chrono::milliseconds(100))) &&
                    p.recorder.obstacleWriters() >= plan.obstacle_sources)
                  return true;
                if (abort()) return aborted = true;  // ends the wait without a recreation
                if (std::chrono::steady_clock::now() >= until) return false;
              }
            },
            timeout);
        return matched && !aborted;
      },
      plan, on_tick);
}

/// Joins numbers with commas at full precision (--q0 and friends).
std::string joinNumbers(const std::vector<double>& v);

}  // namespace tauguard::launch

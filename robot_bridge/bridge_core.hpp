#pragma once
/// \file
/// What both bridges (sim_bridge, robot_bridge) do between the DDS side and the hardware,
/// without DDS: validate commands, the command watchdog with safe torque and a continuous
/// ramp back, torque saturation to the URDF effort limits, and a torque-rate limit
/// (DESIGN.md §5). The hardware sits behind RobotInterface (robot_interface.hpp).
///
/// Modes: Running (commands applied) -> Safe (no valid command for watchdog_cycles cycles:
/// tau_safe = g(q) - D_safe qd) -> Ramping (valid commands again: tau = (1-s) tau_safe + s tau_cmd,
/// s a C1 ramp from 0 to 1 over ramp_time) -> Running. Every output passes saturation and then
/// the rate limit, so the applied torque never jumps by more than rate_limit * period.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "services/latency/watchdog_runs.hpp"
#include "services/model/model.hpp"

namespace tauguard::bridge {

struct BridgeConfig {
  double period = 0.001;    ///< control period [s]
  int watchdog_cycles = 5;  ///< consecutive cycles without a fresh valid command -> safe torque
                            ///< (sized from the soak: docs/latency.md)
  int max_command_age_cycles = 3;     ///< a command answering a state older than this is stale
  double ramp_time = 0.2;             ///< safe -> running blend [s]
  double torque_rate_limit = 2000.0;  ///< per joint [Nm/s | N/s]
  double safe_damping = 2.0;          ///< D_safe per joint [Nms/rad | Ns/m]
  double lockstep_timeout = 2.0;      ///< lockstep: wait this long for the command of a state [s]
  double command_budget =
      0.0007;  ///< real time: wait this long in a cycle for the command answering its state [s]
  /// Real time: the deferred joint_state (the collision server's, docs/dds.md) is written once
  /// the command is in, and this long after the state at the latest, so that a late command
  /// does not make the contact report late too [s]; 0: with the controller's, before the wait.
  double deferred_state_within = 0.0003;
};

/// \brief Reads the `bridge:` section of a YAML file. \throws tauguard::ConfigError
BridgeConfig loadBridgeConfig(const std::string& path);

enum class BridgeMode : std::uint8_t { Running = 0, Safe = 1, Ramping = 2 };
const char* modeName(BridgeMode m);

/// Why a command was dropped. AboveEffort: some |tau_k| exceeds joint k's URDF effort limit (by
/// more than kEffortTolerance, relative): no controller of this robot commands that, so the
/// command is not the controller's (an intruder's 1e6 Nm, a corrupted sample) and is dropped, not
/// saturated.
enum class CommandCheck { Ok, WrongSize, NotFinite, AboveEffort };

/// Relative tolerance of the effort check (a controller that saturates to the limit itself
/// passes, rounding included).
constexpr double kEffortTolerance = 1e-9;

/// What became of a received torque_command (BridgeCore::offerAnswer).
enum class Answer : std::uint8_t {
  Current,  ///< valid, answers the state of this cycle: applied, the wait is over
  Older,    ///< valid, answers an older state within max_command_age_cycles: applied until a newer
            ///< one comes
  Invalid,  ///< NaN/Inf, the wrong number of joints or above the effort limits: dropped, never
            ///< applied
  Foreign,  ///< answers a state this bridge did not send (another session, or a seq ahead of this
            ///< cycle)
  Stale,    ///< answers a state of this session older than max_command_age_cycles
};

/// How long a bridge cycle waits for the command answering its state (DESIGN.md §5). Lockstep:
/// up to lockstep_timeout, offering the state again every kResendNs (a lost sample, a late
/// discovery); a state not answered in time is an overrun. Real time: the command budget,
/// no resend, no overrun (the watchdog counts missing commands). The deferred state (the
/// collision server's) is due once the command is in or deferred_state_within has passed
/// (real time), at once in lockstep (the same-state form waits for the state's own report).
class AnswerWait {
 public:
  static constexpr std::int64_t kResendNs = 50'000'000;
  /// \p stamp_ns: when the cycle's state was sampled (the wait is measured from it).
  AnswerWait(const BridgeConfig& config, bool lockstep, std::int64_t stamp_ns)
      : lockstep_(lockstep),
        give_up_(stamp_ns +
                 static_cast<std::int64_t>(
                     (lockstep ? config.lockstep_timeout : config.command_budget) * 1e9)),
        resend_(lockstep ? stamp_ns + kResendNs : give_up_),
        deferred_(lockstep ? stamp_ns
                           : stamp_ns + static_cast<std::int64_t>(
                                            std::llround(config.deferred_state_within * 1e9))) {}
  /// The deferred state is due at \p now_ns (true once: the caller writes it then).
  bool deferredDue(std::int64_t now_ns) {
    if (deferred_sent_ || now_ns < deferred_) return false;
    deferred_sent_ = true;
    return true;
  }
  /// Whether the deferred state is still to be written (the wait is over: write it now).
  bool deferredPending() {
    if (deferred_sent_) return false;
    deferred_sent_ = true;
    return true;
  }
  /// The wait is over at \p now_ns (unanswered).
  bool expired(std::int64_t now_ns) const { return now_ns >= give_up_; }
  /// Lockstep: the state is due to be offered again at \p now_ns; schedules the next offer.
  bool resendDue(std::int64_t now_ns) {
    if (!lockstep_ || now_ns < resend_) return false;
    resend_ = now_ns + kResendNs;
    return true;
  }
  /// How long to block for commands at \p now_ns: until the next resend or the end of the wait.
  std::int64_t blockNs(std::int64_t now_ns) const {
    std::int64_t until = std::min(give_up_, resend_);
    if (!deferred_sent_) until = std::min(until, deferred_);
    return std::max<std::int64_t>(0, until - now_ns);
  }
  /// Whether an unanswered cycle counts as an overrun (lockstep only).
  bool overrun(bool answered) const { return lockstep_ && !answered; }

 private:
  bool lockstep_;
  std::int64_t give_up_, resend_, deferred_;
  bool deferred_sent_ = false;
};

class BridgeCore {
 public:
  /// \throws std::invalid_argument if a joint has no effort limit in the URDF (saturation
  /// needs one) or the config is inconsistent.
  BridgeCore(const model::Model& model, const BridgeConfig& config);

  /// Checks a received command (size, finiteness, effort limits) without applying it.
  CommandCheck check(std::uint32_t n, const double* tau) const;

  /// Starts the cycle of state \p seq (the state the bridge is about to publish); commands
  /// answering it or up to max_command_age_cycles older ones are fresh.
  void beginCycle(std::uint64_t seq) { current_seq_ = seq; }

  /// The bridge session this core serves (its bridge_id in every state): commands of other
  /// sessions are foreign (offerAnswer).
  void beginSession(std::uint64_t session) { session_ = session; }

  /// The answer selection: a torque_command of \p session answering state \p answered_seq
  /// is checked (size, finiteness), then its session and seq against this cycle's state
  /// (another session or a seq ahead: Foreign), then its age (offerCommand). Counted by kind.
  Answer offerAnswer(std::uint64_t session, std::uint64_t answered_seq, std::uint32_t n,
                     const double* tau);

  /// Offers a command of this session received since the last cycle, answering state \p
  /// answered_seq. Invalid or stale commands are counted and ignored. Returns true if accepted.
  bool offerCommand(std::uint64_t answered_seq, std::uint32_t n, const double* tau);

  /// Ends the cycle begun with beginCycle: the torque to apply, after safety, saturation and
  /// rate limit. Allocates nothing.
  const Eigen::VectorXd& update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd);

  BridgeMode mode() const { return mode_; }
  const Eigen::VectorXd& safeTorque() const { return tau_safe_; }
  const Eigen::VectorXd& applied() const { return tau_out_; }
  std::uint64_t commandsInvalid() const { return invalid_; }
  /// Of the invalid commands, those above the effort limits.
  std::uint64_t commandsAboveEffort() const { return above_effort_; }
  std::uint64_t commandsStale() const { return stale_; }
  std::uint64_t commandsForeign() const { return foreign_; }
  std::uint64_t watchdogTrips() const { return trips_; }
  /// Runs of consecutive cycles without a fresh command since the first one (what the watchdog
  /// counts): the trips any other watchdog_cycles would have given (docs/latency.md).
  const latency::MissRuns& missRuns() const { return miss_runs_; }
  /// Cycles in safe torque after the first command (the start, before it, is not counted).
  std::uint64_t safeCycles() const { return safe_cycles_; }
  std::uint64_t saturatedCycles() const { return saturated_; }
  std::uint64_t rateLimitedCycles() const { return rate_limited_; }
  const BridgeConfig& config() const { return config_; }

 private:
  const model::Model& model_;
  BridgeConfig config_;
  model::Data data_;
  Eigen::VectorXd effort_, tau_cmd_, tau_safe_, tau_target_, tau_out_;
  BridgeMode mode_ = BridgeMode::Safe;  ///< start in safe torque until the controller answers
  bool fresh_ = false, have_command_ = false, started_ = false;
  std::uint64_t command_seq_ = 0;
  int missed_ = 0;
  double ramp_s_ = 0.0;
  std::uint64_t session_ = 0;
  std::uint64_t invalid_ = 0, above_effort_ = 0, stale_ = 0, foreign_ = 0, trips_ = 0,
                saturated_ = 0, rate_limited_ = 0;
  std::uint64_t current_seq_ = 0;
  latency::MissRuns miss_runs_;
  std::uint64_t safe_cycles_ = 0;
};

}  // namespace tauguard::bridge

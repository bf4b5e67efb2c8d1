#include "bridge_node.hpp"

#include <Eigen/Core>

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "robot_bridge/bridge_core.hpp"
#include "services/common/cli_args.hpp"
#include "services/common/paths.hpp"
#include "services/config/config_reader.hpp"
#include "services/dds/endpoints.hpp"
#include "services/dds/observer_copy.hpp"
#include "services/dds/stall_recovery.hpp"
#include "services/model/urdf_loader.hpp"
#include "services/node/identity.hpp"
#include "services/node/law_faults.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/transition_log.hpp"

namespace tauguard::bridge {
namespace {

constexpr const char* kCommonHelp =
    "  --robot URDF             the robot description (the controller uses the same file)\n"
    "  --config YAML            bridge parameters (section `bridge:`; default config/bridge.yaml)\n"
    "  --lockstep               state k waits for the command answering it (reproducible runs); "
    "the\n"
    "                           state is offered again every 50 ms until answered or "
    "lockstep_timeout\n"
    "  --steps N                stop after N cycles (default: until SIGINT/SIGTERM)\n"
    "  --state-to-collision-early  real time: write each state to the collision server (the "
    "deferred\n"
    "                           partition, docs/dds.md) with the controller's, before the "
    "command wait,\n"
    "                           not once the command is in (or bridge.deferred_state_within "
    "after it):\n"
    "                           for a controller with --contact-budget-us (one more send before "
    "the wait;\n"
    "                           lockstep always writes it early)\n"
    "  --wait-subscribers N     before the first cycle, wait until N joint_state readers match\n"
    "                           (the loop's, the deferred ones and the observers' of its "
    "copy: docs/dds.md);\n"
    "                           the participant is recreated each time they have not within the\n"
    "                           stall bound (a stalled DDS Security handshake, docs/security.md)\n"
    "  --stall-bound S          that bound in seconds (default 30)\n"
    "  --collision-model FILE   collision model text to publish in robot_description\n"
    "  --log-level L            trace, debug, info, warn, error (TAUGUARD_LOG_LEVEL)\n";

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The bridge's participant and what hangs on it (recreated together after a stalled handshake).
struct BridgeEndpoints {
  BridgeEndpoints(const dds::DdsOptions& dds_options, const std::string& process)
      : participant(dds_options, process),
        state_writer(participant, "joint_state"),
        deferred_state_writer(participant, "joint_state", "", dds::Partition::Deferred),
        description_writer(participant, "robot_description"),
        // Commands from the controller's writer only (services/dds/writer_pin.hpp): the others
        // are dropped in the receive thread, counted, and raise the alarm.
        command_reader(participant, "torque_command", "",
                       dds::controlStreamPin(dds_options, "torque_command")),
        reporter(participant, process) {
    reporter.watch([this] { return command_reader.pinStatus(); });
  }
  dds::Participant participant;
  /// With the observers' copy (services/dds/observer_copy.hpp): no observer reads the loop's.
  dds::ObservedWriter<msg::JointState, msg::JointStatePubSubType> state_writer;
  /// The same states for the readers off the critical path (the collision server, an obstacle
  /// source's clock), written once the command is in (docs/dds.md "The collision server's
  /// states"): the loop's writer has the controller's reader alone.
  dds::Writer<msg::JointState, msg::JointStatePubSubType> deferred_state_writer;
  dds::Writer<msg::RobotDescription, msg::RobotDescriptionPubSubType> description_writer;
  dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType> command_reader;
  node::LatencyReporter reporter;
};

}  // namespace

int parseBridgeArgs(int argc, char** argv, const std::string& process, const std::string& usage,
                    const std::string& backend_help, const std::vector<std::string>& extra_options,
                    BridgeNodeOptions& o) {
  o.process = process;
  o.config = configDir() + "/bridge.yaml";
  try {
    o.common = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << usage << "\n"
                  << kCommonHelp << backend_help << "\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (a == "--robot")
        o.robot = args.value();
      else if (a == "--config")
        o.config = args.value();
      else if (a == "--lockstep")
        o.lockstep = true;
      else if (a == "--state-to-collision-early")
        o.deferred_state_early = true;
      else if (a == "--steps")
        o.steps = args.whole();
      else if (a == "--q0")
        o.q0 = parseNumberList(args.value(), a);
      else if (a == "--wait-subscribers")
        o.wait_subscribers = static_cast<int>(args.whole());
      else if (a == "--stall-bound")
        o.stall_bound_s = args.seconds(3600.0);
      else if (a == "--collision-model")
        o.collision_model = args.value();
      else if (a == "--log-level")
        o.log_level = args.value();
      else if (std::find(extra_options.begin(), extra_options.end(), a) != extra_options.end())
        o.extra.emplace_back(a, args.value());
      else
        args.unknown();
    }
    if (o.robot.empty()) throw UsageError("--robot is required");
  } catch (const std::exception& e) {
    std::cerr << process << ": " << e.what() << "\n" << usage;
    return 2;
  }
  return -1;
}

int runBridge(
    const BridgeNodeOptions& o, bool robot_paces,
    const std::function<std::unique_ptr<RobotInterface>(const model::Model&)>& make_robot) {
  try {
    node::setupLogging(o.process, o.log_level);
    node::installStopHandlers();
    const model::Model model = model::loadUrdfFile(o.robot);
    BridgeConfig config = loadBridgeConfig(o.config);
    if (o.deferred_state_early) config.deferred_state_within = 0.0;
    BridgeCore core(model, config);
    const int n = model.nv;
    if (n > static_cast<int>(msg::MAX_JOINTS))
      throw std::runtime_error(o.robot + ": " + std::to_string(n) +
                               " joints; messages carry at most " +
                               std::to_string(msg::MAX_JOINTS));
    if (!o.q0.empty() && static_cast<int>(o.q0.size()) != n)
      throw UsageError("--q0: expected " + std::to_string(n) + " values, got " +
                       std::to_string(o.q0.size()));
    std::unique_ptr<RobotInterface> robot = make_robot(model);
    robot->configure(model);
    node::applyRealtime(o.common.realtime);

    msg::RobotDescription description;
    description.name(model.name);
    description.urdf(readFile(o.robot));
    if (!o.collision_model.empty()) description.collision_model(readFile(o.collision_model));
    const node::RobotIdentity identity =
        node::robotIdentity(model);  // the start-up exchange (services/node/identity.hpp)
    description.robot_id(identity.id);
    description.joint_names(node::joinNames(identity.joints));
    description.link_names(node::joinNames(identity.links));

    // The participant and its endpoints, recreated when the joint_state readers awaited by
    // --wait-subscribers have not matched within the stall bound (a stalled DDS Security
    // handshake, services/dds/stall_recovery.hpp); the same participant name, so the readers'
    // writer pins accept the new writers once the old ones are gone.
    dds::Recreatable<BridgeEndpoints> endpoints(
        o.process + " participant",
        [&](int) {
          auto e = std::make_unique<BridgeEndpoints>(o.common.dds, o.process);
          e->description_writer.write(description);
          return e;
        },
        // As long as it takes (the readers' processes may start late): a new participant per
        // bound without a match, never giving up.
        dds::StallPolicy{std::chrono::milliseconds(std::lround(o.stall_bound_s * 1e3)),
                         std::numeric_limits<int>::max()});
    if (o.wait_subscribers > 0) {
      spdlog::info("waiting for {} joint_state subscriber(s)", o.wait_subscribers);
      const bool matched = endpoints.waitMatched(
          std::to_string(o.wait_subscribers) + " joint_state reader(s)",
          [&](BridgeEndpoints& e, std::chrono::milliseconds wait) {
            const auto until = std::chrono::steady_clock::now() + wait;
            while (!node::stopRequested()) {
              // The loop's readers, the deferred ones (the collision server) and the observers of
              // its copy (a recorder that should see the first state): docs/dds.md.
              if (e.state_writer.readers() + e.deferred_state_writer.matched() >=
                  o.wait_subscribers)
                return true;
              std::this_thread::sleep_for(std::chrono::milliseconds(10));
              if (std::chrono::steady_clock::now() >= until) return false;
            }
            return true;  // a stop request: the loop below ends at once
          },
          std::chrono::hours(24 * 365));
      if (!matched)  // every attempt's handshake stalled: no point in a run without its readers
        throw std::runtime_error(
            std::to_string(o.wait_subscribers) + " joint_state reader(s) not matched after " +
            std::to_string(endpoints.attempt()) +
            " participants (--wait-subscribers; a stalled DDS handshake, docs/security.md)");
      if (endpoints.recreations() > 0)
        spdlog::warn("joint_state readers matched after {} participant recreation(s)",
                     endpoints.recreations());
    }
    BridgeEndpoints& e = endpoints.get();
    auto& state_writer = e.state_writer;
    auto& deferred_state_writer = e.deferred_state_writer;
    auto& command_reader = e.command_reader;
    node::LatencyReporter& reporter = e.reporter;

    latency::StageLatencies stages;
    const int st_e2e = stages.addStage("e2e");
    const int st_cycle = stages.addStage("cycle");
    const int st_e2e_all = stages.addStage("e2e_all", true);  // the whole run, for benchmarks
    node::ReportCounters counters;
    Eigen::VectorXd q(n), qd(n), tau_meas(n);
    msg::JointState state;
    msg::TorqueCommand command;
    state.n(static_cast<std::uint32_t>(n));
    std::random_device rd;
    const std::uint64_t bridge_id = (static_cast<std::uint64_t>(rd()) << 32) | rd();
    state.header().bridge_id(bridge_id);
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(config.period * 1e9));
    auto next_wake = std::chrono::steady_clock::now();
    BridgeMode last_mode = core.mode();
    spdlog::info("{} DOF, {}, period {} ms, watchdog {} cycles", n,
                 o.lockstep ? "lockstep" : "real time", config.period * 1e3,
                 config.watchdog_cycles);

    // The controller's law faults (torque_command.law_faults) of the commands applied: logged
    // when they start and end, at most a line a second, and counted.
    node::ThrottledTransitions law_fault_log(1'000'000'000);
    std::uint8_t law_faults = 0;
    std::uint64_t law_fault_commands = 0;

    core.beginSession(bridge_id);
    auto takeCommands = [&]() {
      bool answered = false;
      while (command_reader.take(command)) {
        ++counters.samples_received;
        const Answer a = core.offerAnswer(command.header().bridge_id(), command.header().seq(),
                                          command.n(), command.tau().data());
        if (a == Answer::Invalid) {
          ++counters.samples_invalid;  // NaN/Inf/wrong size: dropped, never applied
          continue;
        }
        if (a == Answer::Foreign) {
          ++counters.samples_foreign;  // answers a state this bridge has not sent: not applied
          continue;
        }
        const std::int64_t e2e = node::monotonicNs() - command.header().stamp_ns();
        stages.record(st_e2e, e2e);
        stages.record(st_e2e_all, e2e);
        if (a == Answer::Current) {
          law_faults = command.law_faults();
          law_fault_commands += law_faults != 0;
        }
        answered = answered || a == Answer::Current;
      }
      return answered;
    };

    for (std::uint64_t seq = 0;
         !node::stopRequested() && (o.steps < 0 || static_cast<long>(seq) < o.steps); ++seq) {
      if (!robot->read(q, qd, tau_meas)) {
        spdlog::warn("no state from the robot: holding");
        --seq;
        continue;
      }
      const std::int64_t stamp = node::monotonicNs();
      state.header().seq(seq);
      state.header().stamp_ns(stamp);
      for (int k = 0; k < n; ++k) {
        state.q()[static_cast<std::size_t>(k)] = q[k];
        state.dq()[static_cast<std::size_t>(k)] = qd[k];
        state.tau_measured()[static_cast<std::size_t>(k)] = tau_meas[k];
      }
      state.bridge_mode(static_cast<std::uint8_t>(core.mode()));
      core.beginCycle(seq);
      state_writer.write(state);

      // Wait for the command answering this state: in lockstep as long as lockstep_timeout
      // (offering the state again every 50 ms), in real time for the command budget, so a
      // command is applied in the cycle of the state it answers and the end-to-end latency is
      // taken when it arrives.
      {
        // The deferred state (the collision server's, docs/dds.md "The collision server's
        // states"): once the command is in, or deferred_state_within after the state at the
        // latest (real time; lockstep: at once). Its send before the wait cost the controller's
        // state ~20 µs.
        AnswerWait wait(config, o.lockstep, stamp);
        if (wait.deferredDue(node::monotonicNs())) deferred_state_writer.write(state);
        bool answered = takeCommands();
        while (!answered && !node::stopRequested()) {
          const std::int64_t now = node::monotonicNs();
          if (wait.expired(now)) break;
          if (wait.deferredDue(now)) deferred_state_writer.write(state);
          if (wait.resendDue(now)) {  // a lost sample or a late discovery: offer the state again
            state_writer.write(state);
            deferred_state_writer.write(state);
          }
          command_reader.waitForData(std::chrono::nanoseconds(wait.blockNs(now)));
          answered = takeCommands();
        }
        if (wait.deferredPending()) deferred_state_writer.write(state);
        if (wait.overrun(answered)) ++counters.overruns;  // lockstep: a state not answered in time
      }

      const std::int64_t t0 = node::monotonicNs();
      const Eigen::VectorXd& tau = core.update(q, qd);
      robot->write(tau);
      stages.record(st_cycle, node::monotonicNs() - t0);
      ++counters.cycles;

      if (law_fault_log.update(law_faults,
                               node::monotonicNs())) {  // of the newest command answering its state
        if (law_fault_log.current() != 0)
          spdlog::warn(
              "state {}: the controller reports a law fault: {} ({} change(s)); commands with law "
              "faults so far {}",
              seq, node::lawFaultsName(law_fault_log.current()), law_fault_log.changes(),
              law_fault_commands);
        else
          spdlog::info(
              "state {}: the controller's law faults ended{} ({} change(s)); commands with law "
              "faults so far {}",
              seq, law_fault_log.previous() != 0 ? "" : " (they came and went)",
              law_fault_log.changes(), law_fault_commands);
      }
      if (core.mode() != last_mode) {
        if (core.mode() == BridgeMode::Safe)
          spdlog::warn("state {}: no valid command for {} cycles: safe torque", seq,
                       config.watchdog_cycles);
        else
          spdlog::info("state {}: {}", seq, modeName(core.mode()));
        last_mode = core.mode();
      }
      counters.mode = static_cast<std::uint8_t>(core.mode());
      counters.deadline_missed_offered = state_writer.deadlineMissed();
      counters.observer_copies_dropped = state_writer.copy().dropped();
      counters.deadline_missed_requested = command_reader.deadlineMissed();
      reporter.maybePublish(node::monotonicNs(), stages, counters);

      if (!o.lockstep && !robot_paces) {
        next_wake += period;
        const auto now = std::chrono::steady_clock::now();
        if (now > next_wake) {
          ++counters.overruns;
          next_wake = now;  // skip: never catch up with a burst
        } else {
          std::this_thread::sleep_until(next_wake);
        }
      }
    }
    reporter.publishNow(node::monotonicNs(), stages, counters);
    spdlog::info(
        "stopped after {} cycles; watchdog trips {}, invalid commands {}, stale {}, commands with "
        "law faults {}",
        counters.cycles, core.watchdogTrips(), counters.samples_invalid, core.commandsStale(),
        law_fault_commands);
    // Read by soak and bench latency (docs/latency.md): the trips of every watchdog_cycles, and
    // the whole run's end-to-end latency (a short run may end before a reader of its
    // latency_report matched).
    const latency::LatencyHistogram& all = stages.histogram(st_e2e_all);
    spdlog::info("e2e_all count {} p50_us {} p99_us {} max_us {} over_1ms {} cycles {} overruns {}",
                 all.count(), all.quantileUs(0.5), all.quantileUs(0.99), all.maxUs(),
                 all.countAbove(1000.0), counters.cycles, counters.overruns);
    // States answered within three budgets (each state is answered once in real time): the
    // command budget (applied in its own cycle), the period (before the next state) and the
    // command age (still applied: max_command_age_cycles periods). The real-time test reads it.
    const double budget_us = config.command_budget * 1e6, period_us = config.period * 1e6,
                 age_us = config.max_command_age_cycles * config.period * 1e6;
    spdlog::info(
        "answered_within budget_us {:.0f} {} period_us {:.0f} {} command_age_us {:.0f} {} of {} "
        "states",
        budget_us, all.count() - all.countAbove(budget_us), period_us,
        all.count() - all.countAbove(period_us), age_us, all.count() - all.countAbove(age_us),
        counters.cycles);
    spdlog::info("watchdog trips {} safe-torque cycles {} miss runs: {}", core.watchdogTrips(),
                 core.safeCycles(), core.missRuns().format());
    return 0;
  } catch (const UsageError& e) {
    std::cerr << o.process << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << o.process << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::bridge

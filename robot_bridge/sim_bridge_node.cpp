// sim_bridge: the robot simulated in MuJoCo behind the bridge core, on DDS.
//   publishes joint_state (every cycle), robot_description (once, transient local),
//   latency_report (1 Hz); subscribes torque_command.
// Real time: cycles at absolute steady_clock deadlines; the newest valid command is applied.
// Lockstep: state k is published, then the bridge waits (lockstep_timeout) for the command
// answering k, republishing state k every resend interval so a lost sample or a late
// discovery does not stall the run; the run is reproducible on a loaded machine.
#include <Eigen/Core>

#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "robot_bridge/bridge_core.hpp"
#include "robot_bridge/mujoco_robot.hpp"
#include "services/common/cli_args.hpp"
#include "services/common/paths.hpp"
#include "services/common/yaml_params.hpp"
#include "services/model/urdf_loader.hpp"
#include "services/node/node_runtime.hpp"

namespace tb = tauguard::bridge;
namespace tn = tauguard::node;
namespace td = tauguard::dds;
namespace msg = tauguard::msg;

namespace {

constexpr const char* kUsage =
    "usage: tauguard_sim_bridge --robot URDF [--config YAML] [--lockstep] [--steps N] [--q0 a,b,...]\n"
    "                           [--wait-subscribers N] [--collision-model FILE] [--log-level L] [DDS options]\n";
constexpr const char* kHelp =
    "The robot simulated in MuJoCo (the same URDF the controller uses), 1 kHz, behind the bridge core:\n"
    "command watchdog -> safe torque (gravity compensation + joint damping) and a continuous ramp back,\n"
    "saturation to the URDF effort limits, torque-rate limit.\n\n"
    "  --robot URDF             the robot description\n"
    "  --config YAML            bridge parameters (section `bridge:`; default config/bridge.yaml)\n"
    "  --lockstep               step k waits for the command answering state k (reproducible runs)\n"
    "  --steps N                stop after N cycles (default: run until SIGINT/SIGTERM)\n"
    "  --q0 a,b,...             initial joint positions (default: all zero)\n"
    "  --wait-subscribers N     before the first cycle, wait until N joint_state readers match (default 0)\n"
    "  --collision-model FILE   collision model text to publish in robot_description\n"
    "  --log-level L            trace, debug, info, warn, error\n";

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot, config_path = tauguard::configDir() + "/bridge.yaml", q0_text, log_level, collision_model;
  bool lockstep = false;
  long steps = -1;
  int wait_subscribers = 0;
  td::DdsOptions dds_options;
  try {
    dds_options = td::ddsOptions(argc, argv);
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&](const char* name) -> std::string {
        if (i + 1 >= argc) throw tauguard::UsageError(std::string(name) + " needs a value");
        return argv[++i];
      };
      if (a == "--help" || a == "-h") {
        std::cout << kUsage << "\n" << kHelp << "\n" << td::ddsOptionsHelp();
        return 0;
      } else if (a == "--robot") robot = next("--robot");
      else if (a == "--config") config_path = next("--config");
      else if (a == "--lockstep") lockstep = true;
      else if (a == "--steps") steps = static_cast<long>(tauguard::parseNumberList(next("--steps"), "--steps").front());
      else if (a == "--q0") q0_text = next("--q0");
      else if (a == "--wait-subscribers") wait_subscribers = static_cast<int>(tauguard::parseNumberList(next("--wait-subscribers"), "--wait-subscribers").front());
      else if (a == "--collision-model") collision_model = next("--collision-model");
      else if (a == "--log-level") log_level = next("--log-level");
      else throw tauguard::UsageError("unknown option " + a);
    }
    if (robot.empty()) throw tauguard::UsageError("--robot is required");
  } catch (const std::exception& e) {
    std::cerr << "sim_bridge: " << e.what() << "\n" << kUsage;
    return 2;
  }

  try {
    tn::setupLogging("sim_bridge", log_level);
    tn::installStopHandlers();
    const tauguard::model::Model model = tauguard::model::loadUrdfFile(robot);
    const tb::BridgeConfig config = tb::loadBridgeConfig(config_path);
    tb::BridgeCore core(model, config);
    tb::MujocoRobot sim(robot, config.period);
    sim.configure(model);
    const int n = model.nv;
    if (n > static_cast<int>(msg::MAX_JOINTS)) throw std::runtime_error("the robot has " + std::to_string(n) + " joints, messages carry at most 64");
    Eigen::VectorXd q(n), qd(n), tau_meas(n);
    if (!q0_text.empty()) {
      const auto v = tauguard::parseNumberList(q0_text, "--q0");
      if (static_cast<int>(v.size()) != n) throw tauguard::UsageError("--q0: expected " + std::to_string(n) + " values, got " + std::to_string(v.size()));
      sim.setState(Eigen::Map<const Eigen::VectorXd>(v.data(), n), Eigen::VectorXd::Zero(n));
    }

    td::Participant participant(dds_options, "sim_bridge");
    td::Writer<msg::JointState, msg::JointStatePubSubType> state_writer(participant, "joint_state");
    td::Writer<msg::RobotDescription, msg::RobotDescriptionPubSubType> description_writer(participant, "robot_description");
    td::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType> command_reader(participant, "torque_command");
    tn::LatencyReporter reporter(participant, "sim_bridge");

    msg::RobotDescription description;
    description.name(model.name);
    description.urdf(readFile(robot));
    if (!collision_model.empty()) description.collision_model(readFile(collision_model));
    description_writer.write(description);

    if (wait_subscribers > 0) {
      spdlog::info("waiting for {} joint_state subscriber(s)", wait_subscribers);
      while (!tn::stopRequested() && !state_writer.waitForMatched(wait_subscribers, std::chrono::milliseconds(200))) {
      }
    }

    tauguard::latency::StageLatencies stages;
    const int st_e2e = stages.addStage("e2e");
    const int st_cycle = stages.addStage("cycle");
    tn::ReportCounters counters;
    msg::JointState state;
    msg::TorqueCommand command;
    state.n(static_cast<std::uint32_t>(n));
    state.bridge_id(std::random_device{}() | (static_cast<std::uint64_t>(std::random_device{}()) << 32));
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(config.period * 1e9));
    auto next_wake = std::chrono::steady_clock::now();
    tb::BridgeMode last_mode = core.mode();
    spdlog::info("{} DOF, {} mode, period {} ms, watchdog {} cycles", n, lockstep ? "lockstep" : "real-time", config.period * 1e3,
                 config.watchdog_cycles);

    auto takeCommands = [&](std::uint64_t seq, std::int64_t now) {
      bool answered = false;
      while (command_reader.take(command)) {
        ++counters.samples_received;
        if (command.header().seq() > seq) continue;  // answers a state of another bridge run
        if (core.check(command.n(), command.tau().data()) != tb::CommandCheck::Ok) {
          ++counters.samples_invalid;
          continue;
        }
        stages.record(st_e2e, now - command.header().stamp_ns());
        if (core.offerCommand(command.header().seq(), command.n(), command.tau().data()) && command.header().seq() == seq) answered = true;
      }
      return answered;
    };

    for (std::uint64_t seq = 0; !tn::stopRequested() && (steps < 0 || static_cast<long>(seq) < steps); ++seq) {
      sim.read(q, qd, tau_meas);
      const std::int64_t stamp = tn::monotonicNs();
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

      if (lockstep) {
        const std::int64_t give_up = stamp + static_cast<std::int64_t>(config.lockstep_timeout * 1e9);
        std::int64_t resend = stamp + 50'000'000;
        bool answered = takeCommands(seq, tn::monotonicNs());
        while (!answered && !tn::stopRequested()) {
          const std::int64_t now = tn::monotonicNs();
          if (now >= give_up) break;
          if (now >= resend) {
            state_writer.write(state);  // lost sample or late discovery: offer the same state again
            resend = now + 50'000'000;
          }
          command_reader.waitForData(std::chrono::nanoseconds(std::min(give_up, resend) - now));
          answered = takeCommands(seq, tn::monotonicNs());
        }
      } else {
        takeCommands(seq, tn::monotonicNs());
      }

      const std::int64_t t0 = tn::monotonicNs();
      const Eigen::VectorXd& tau = core.update(q, qd);
      sim.write(tau);
      stages.record(st_cycle, tn::monotonicNs() - t0);
      ++counters.cycles;

      if (core.mode() != last_mode) {
        if (core.mode() == tb::BridgeMode::Safe) spdlog::warn("state {}: no valid command for {} cycles: safe torque", seq, config.watchdog_cycles);
        else spdlog::info("state {}: {}", seq, tb::modeName(core.mode()));
        last_mode = core.mode();
      }
      counters.mode = static_cast<std::uint8_t>(core.mode());
      counters.deadline_missed_offered = state_writer.deadlineMissed();
      counters.deadline_missed_requested = command_reader.deadlineMissed();
      counters.samples_invalid = counters.samples_invalid;
      reporter.maybePublish(tn::monotonicNs(), stages, counters);

      if (!lockstep) {
        next_wake += period;
        const auto now = std::chrono::steady_clock::now();
        if (now > next_wake) {
          ++counters.overruns;
          next_wake = now;  // skip: never try to catch up with a burst
        } else {
          std::this_thread::sleep_until(next_wake);
        }
      }
    }
    spdlog::info("stopped after {} cycles; watchdog trips {}, invalid commands {}, stale {}", counters.cycles, core.watchdogTrips(),
                 counters.samples_invalid, core.commandsStale());
    return 0;
  } catch (const tauguard::UsageError& e) {
    std::cerr << "sim_bridge: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sim_bridge: " << e.what() << "\n";
    return 1;
  }
}

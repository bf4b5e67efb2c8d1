// tauguard: the one command-line front end (DESIGN.md §7).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "services/node/process.hpp"
#include <iostream>
#include <string>

#include "bench_command.hpp"
#include "bench_latency.hpp"
#include "bench_recording.hpp"
#include "demo_command.hpp"
#include "inspect_model.hpp"
#include "soak_command.hpp"
#include "apps/cli/fit_command.hpp"
#include "apps/cli/inspect_distances.hpp"
#include "apps/cli/validate_command.hpp"
#include "apps/experiments/experiment_command.hpp"
#include "apps/record/record_commands.hpp"
#include "apps/record/target_command.hpp"

namespace {

constexpr const char* kUsage =
    "usage: tauguard <command> [options]   (tauguard <command> --help for each)\n\n"
    "commands:\n"
    "  demo                 the main job: a self-collision-avoidance demo (see --help)\n"
    "  inspect model        a URDF in tauguard's rigid-body model: joints, limits, M, g, c, "
    "Jacobians\n"
    "  inspect distances    the collision model and the reported contact-point pairs at a "
    "configuration\n"
    "  bench                the benchmarks (model update vs MuJoCo, distance query, controller "
    "step)\n"
    "  bench latency        end-to-end latency of the services vs a raw Fast DDS ping-pong (60 s)\n"
    "  bench recording      MB per minute of a recording of the soak at 1 kHz, per topic (60 s)\n"
    "  soak                 the whole system in real time for 10 minutes: memory growth, deadline "
    "misses\n"
    "  fit URDF -o DIR      collision volumes fitted to a robot's meshes, its pair matrix (SRDF)\n"
    "  validate FILE...     offline check and cross-check of URDF, collision YAML, SRDF, "
    "controller, bridge, scene\n"
    "  run <process>        run one service process (sim_bridge, robot_bridge, collision_server, "
    "controller)\n"
    "  monitor              the live latency/activation monitor\n"
    "  obstacles --scene F  a scripted obstacle source: publishes a scene's obstacles "
    "(docs/obstacles.md)\n"
    "  record               record every topic into an MCAP file (docs/recording.md)\n"
    "  replay FILE.mcap     republish a recording on a DDS domain\n"
    "  target               move the controller's Cartesian task: publish task_target\n"
    "  viz                  the live view: Foxglove WebSocket server and the built-in page "
    "(docs/viz.md)\n"
    "  experiment <name>    the paper's experiments\n";

/// `tauguard run <process> ...` and `tauguard monitor ...`: replace this process by the
/// process's own executable, installed beside tauguard.
int execProcess(const std::string& process, int argc, char** argv) {
  static const char* kProcesses[] = {"sim_bridge", "robot_bridge", "collision_server",
                                     "controller", "monitor",      "udp_sim_peer",
                                     "viz",        "obstacles"};
  bool known = false;
  for (const char* p : kProcesses) known = known || process == p;
  if (!known) {
    std::cerr
        << "tauguard run: unknown process '" << process
        << "' (sim_bridge, robot_bridge, collision_server, controller, monitor, udp_sim_peer)\n";
    return 2;
  }
  const std::string exe = tauguard::node::executableDir() + "/tauguard_" + process;
  std::vector<char*> args;
  args.push_back(const_cast<char*>(exe.c_str()));
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  ::execv(exe.c_str(), args.data());
  std::cerr << "tauguard run: cannot start " << exe << ": " << std::strerror(errno) << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  if (cmd == "inspect") {
    if (argc < 3 || !std::strcmp(argv[2], "--help") || !std::strcmp(argv[2], "-h")) {
      std::cout << "usage: tauguard inspect model <urdf> ... | tauguard inspect distances --robot "
                   "... (each with --help)\n";
      return argc < 3 ? 2 : 0;
    }
    const std::string what = argv[2];
    if (what == "model") return tauguard::cli::inspectModelMain(argc - 2, argv + 2);
    if (what == "distances") return tauguard::collision::inspectDistancesMain(argc - 2, argv + 2);
    std::cerr << "tauguard inspect: unknown subject '" << what << "' (model, distances)\n";
    return 2;
  }
  if (cmd == "soak") return tauguard::cli::soakMain(argc - 1, argv + 1);
  if (cmd == "bench") {
    if (argc >= 3 && !std::strcmp(argv[2], "latency"))
      return tauguard::cli::benchLatencyMain(argc - 2, argv + 2);
    if (argc >= 3 && !std::strcmp(argv[2], "recording"))
      return tauguard::cli::benchRecordingMain(argc - 2, argv + 2);
    return tauguard::cli::benchMain(argc - 1, argv + 1);
  }
  if (cmd == "fit") return tauguard::cli::fitMain(argc - 1, argv + 1);
  if (cmd == "validate") return tauguard::cli::validateMain(argc - 1, argv + 1);
  if (cmd == "demo") return tauguard::cli::demoMain(argc - 1, argv + 1);
  if (cmd == "experiment") return tauguard::experiments::experimentMain(argc - 1, argv + 1);
  if (cmd == "run") {
    if (argc < 3 || !std::strcmp(argv[2], "--help") || !std::strcmp(argv[2], "-h")) {
      std::cout << "usage: tauguard run "
                   "<sim_bridge|robot_bridge|collision_server|controller|monitor|udp_sim_peer> "
                   "[options]\n"
                   "Runs one service process in the foreground (tauguard run <process> --help for "
                   "its options).\n";
      return argc < 3 ? 2 : 0;
    }
    return execProcess(argv[2], argc - 3, argv + 3);
  }
  if (cmd == "monitor") return execProcess("monitor", argc - 2, argv + 2);
  if (cmd == "viz") return execProcess("viz", argc - 2, argv + 2);
  if (cmd == "obstacles") return execProcess("obstacles", argc - 2, argv + 2);
  if (cmd == "target") return tauguard::record::targetMain(argc - 1, argv + 1);
  if (cmd == "record") return tauguard::record::recordMain(argc - 1, argv + 1);
  if (cmd == "replay") return tauguard::record::replayMain(argc - 1, argv + 1);
  std::cerr << "tauguard: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}

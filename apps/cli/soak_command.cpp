#include "soak_command.hpp"

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <cmath>
#include <map>
#include <sstream>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "apps/launch/cpu_plan.hpp"
#include "apps/launch/launcher.hpp"
#include "apps/launch/security_setup.hpp"
#include "apps/launch/system_recorder.hpp"
#include "services/collision/collision_model.hpp"
#include "controller/scene.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/common/cli_args.hpp"
#include "apps/bench/round_trip.hpp"
#include "services/common/json_writer.hpp"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/realtime.hpp"

namespace tauguard::cli {
namespace {

constexpr const char* kUsage =
    "usage: tauguard soak [--duration S] [--warmup S] [--domain N] [--csv FILE] [--logs DIR] "
    "[--security DIR | --insecure] [--json] [--loop-cpu N] [real-time options]\n";
constexpr const char* kHelp =
    "A long real-time run of the whole system: sim_bridge (real time, 1 kHz), collision_server, "
    "controller\n"
    "(config/scenes/soak.yaml: Experiment #2's trajectory repeated) and monitor, each its own "
    "process.\n"
    "Every second it reads each process's resident memory (VmRSS of /proc/PID/status) and the "
    "processes'\n"
    "latency_report counters. After the run it reports, per process, the resident memory at the "
    "end of the\n"
    "warm-up, at the end and its growth, and the deadline misses after the warm-up against the "
    "bridge's cycles.\n"
    "Goals (issue 7): every process grows by less than 1 MB after warm-up; deadline misses under "
    "0.1 % of cycles.\n"
    "Prints a progress line every 10 s (standard error with --json) and keeps the processes' "
    "logs.\n"
    "Exits 0 when the run completed (goals met or not: the figures say), 1 if a process died "
    "(named, with\n"
    "its exit code and the end of its log).\n"
    "  --duration S   run length, default 600 (10 minutes)\n"
    "  --warmup S     memory and counters are compared from this time on, default 60\n"
    "  --domain N     DDS domain, default 88\n"
    "  --csv FILE     one row per second: t_s, then the RSS [kB] of each process\n"
    "  --logs DIR     the processes' logs (default: a new folder tauguard-soak-PID in the "
    "temporary directory)\n"
    "  --json         the figures as one JSON object\n"
    "  --loop-cpu N   the bridge and the controller on CPU N, the other processes on the other "
    "CPUs\n"
    "                 (apps/launch/cpu_plan.hpp, docs/latency.md; not with --cpus)\n";

/// Resident memory [kB] of \p pid, -1 if it is gone.
long residentKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kb = -1;
      in >> kb;
      return kb;
    }
    in.ignore(4096, '\n');
  }
  return -1;
}

struct ProcessFigures {
  long rss_warm_kb = -1, rss_end_kb = -1, rss_max_kb = -1;
  std::uint64_t misses_warm = 0, misses_end = 0;
  std::uint64_t cycles_warm = 0, cycles_end = 0;
};

std::uint64_t misses(const msg::LatencyReport& r) {
  return r.deadline_missed_requested() + r.deadline_missed_offered();
}

}  // namespace

int soakMain(int argc, char** argv) {
  double duration = 600, warmup = 60;
  int domain = 88;
  bool json = false;
  launch::SecurityChoice security_choice;
  std::string csv_path, logs;
  node::RealtimeOptions realtime;
  launch::CpuPlan cpus;
  try {
    realtime = node::realtimeOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n"
                  << kHelp << "\n"
                  << launch::securityOptionsHelp() << node::realtimeOptionsHelp()
                  << "  (passed on to the four processes)\n";
        return 0;
      } else if (a == "--duration")
        duration = args.number(1);
      else if (a == "--warmup")
        warmup = args.number(0);
      else if (a == "--domain")
        domain = static_cast<int>(args.whole());
      else if (a == "--csv")
        csv_path = args.value();
      else if (a == "--logs")
        logs = args.value();
      else if (a == "--json")
        json = true;
      else if (a == "--loop-cpu")
        cpus = launch::loopCpuPlan(args.whole());
      else if (!launch::parseSecurityOption(
                   a, [&] { return args.value(); }, security_choice))
        args.unknown();
    }
    if (warmup >= duration) throw UsageError("--warmup must be shorter than --duration");
    if (cpus.active() && !realtime.cpus.empty())
      throw UsageError("--loop-cpu and --cpus (TAUGUARD_CPUS) both place the processes: give one");
  } catch (const std::exception& e) {
    std::cerr << "tauguard soak: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    const std::string dir = logs.empty() ? (std::filesystem::temp_directory_path() /
                                            ("tauguard-soak-" + std::to_string(::getpid())))
                                               .string()
                                         : logs;
    const collision::RobotSetup setup = collision::loadRobot("justin19");
    const std::string scene_path = configDir() + "/scenes/soak.yaml";
    const controller::Scene scene = controller::loadScene(scene_path, setup.model.nv);
    const double period = bridge::loadBridgeConfig(configDir() + "/bridge.yaml").period;
    std::FILE* progress = json ? stderr : stdout;

    const std::string security =
        launch::resolveSecurity(security_choice, "tauguard soak", std::cerr);
    const dds::DdsOptions o = launch::recorderOptions(domain, security);
    node::RecordedStreams streams;    // the reports only: a long run records no control stream
    streams.joint_state = streams.torque_command = false;
    // Recreated by the launcher's discovery wait when its handshake with a service stalls.
    dds::Recreatable<launch::RecorderParts> recorder("the soak's recorder", [&](int) {
      return std::make_unique<launch::RecorderParts>(
          o, "soak", static_cast<std::uint32_t>(setup.model.nv), streams);
    });

    launch::SystemOptions so;
    so.domain = domain;
    so.log_dir = dir;
    so.security_dir = security;
    so.realtime_args = node::realtimeArguments(realtime);
    launch::Launcher launcher(so);
    launch::RunPlan plan;
    // The monitor gets no real-time priority (it must not compete with the control loop), but
    // locked memory if the others have it: its readers' history pools are then resident from
    // the start, and RSS growth means a leak, not a high-water mark of a burst.
    plan.services = {
        launch::service("collision_server", {"--robot", "justin19"}, true),
        launch::service("controller",
                        {"--robot", setup.urdf_path, "--scene", scene_path, "--period",
                         launch::joinNumbers({period})},
                        true),
        launch::silent(launch::service(
            "monitor", realtime.lock_memory ? std::vector<std::string>{"--json", "--lock-memory"}
                                            : std::vector<std::string>{"--json"}))};
    plan.driver = launch::service(
        "sim_bridge",
        {"--robot", setup.urdf_path, "--q0", launch::joinNumbers(scene.q0), "--wait-subscribers",
         "3", "--steps", std::to_string(std::lround(duration / period))},
        true);
    plan.max_wall_s = duration + 120;
    cpus.place(plan);
    const std::vector<std::string> names = {"collision_server", "controller", "monitor",
                                            "sim_bridge"};

    std::ofstream csv;
    if (!csv_path.empty()) {
      csv.open(csv_path);
      if (!csv) throw std::runtime_error(csv_path + ": cannot open for writing");
      csv << "t_s";
      for (const auto& n : names) csv << ',' << n << "_rss_kb";
      csv << '\n';
    }
    std::fprintf(progress, "soak: CPU plan: %s\n", cpus.describe().c_str());
    std::fprintf(progress, "soak: %.0f s (warm-up %.0f s) on domain %d, logs in %s\n", duration,
                 warmup, domain, dir.c_str());
    std::fflush(progress);

    std::map<std::string, ProcessFigures> fig;
    std::chrono::steady_clock::time_point
        t0;  // the bridge's start: one tick period before the first tick
    bool warm = false;
    long second = 0;
    // Once a second (the launcher's tick): each process's resident memory and report counters.
    auto tick = [&] {
      if (++second == 1) t0 = std::chrono::steady_clock::now() - std::chrono::seconds(1);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::map<std::string, msg::LatencyReport> last = recorder.get().recorder.reports();
      if (csv.is_open()) csv << t;
      for (std::size_t i = 0; i < launcher.size(); ++i) {
        const long kb = residentKb(launcher.child(i).pid);
        ProcessFigures& f = fig[launcher.child(i).name];
        if (kb >= 0) {
          if (warm) f.rss_max_kb = std::max(f.rss_max_kb, kb);
          f.rss_end_kb = kb;
        }
        if (csv.is_open()) csv << ',' << kb;
      }
      if (csv.is_open()) csv << '\n';
      if (!warm && t >= warmup) {
        warm = true;
        for (const auto& n : names) {
          fig[n].rss_warm_kb = fig[n].rss_max_kb = fig[n].rss_end_kb;
          if (last.count(n))
            fig[n].misses_warm = misses(last[n]), fig[n].cycles_warm = last[n].cycles();
        }
      }
      if (second % 10 == 0) {
        const std::uint64_t cycles = last.count("sim_bridge") ? last["sim_bridge"].cycles() : 0;
        std::uint64_t all_misses = 0;
        for (const auto& [n, r] : last) all_misses += misses(r);
        std::fprintf(progress, "  t=%4.0f s of %.0f: bridge cycles %lu, deadline misses %lu;", t,
                     duration, static_cast<unsigned long>(cycles),
                     static_cast<unsigned long>(all_misses));
        for (const auto& n : names)
          std::fprintf(progress, "  %s %ld kB", n.c_str(), fig[n].rss_end_kb);
        std::fprintf(progress, "\n");
        std::fflush(progress);
      }
    };
    const launch::RunOutcome outcome = launch::runSystem(launcher, recorder, plan, tick);
    if (!outcome.ok()) {
      std::cerr << "tauguard soak: " << outcome.describe() << "\n(logs kept in " << dir << ")\n";
      return 1;
    }
    std::map<std::string, msg::LatencyReport> last = recorder.get().recorder.reports();
    if (!warm) throw std::runtime_error("the run ended before the warm-up did");
    // The bridge's watchdog over the whole run (its exit line): trips, safe-torque cycles and
    // the runs of missed cycles, i.e. the trips every other watchdog_cycles would have had.
    bench::BridgeWatchdog watchdog;
    {
      std::ifstream in(launcher.path("sim_bridge.log"));
      std::stringstream text;
      text << in.rdbuf();
      try {
        watchdog = bench::parseBridgeWatchdog(text.str());
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(std::string(e.what()) + " (" + launcher.path("sim_bridge.log") +
                                 ")");
      }
    }
    const int watchdog_cycles =
        bridge::loadBridgeConfig(configDir() + "/bridge.yaml").watchdog_cycles;
    const auto perMin = [&](std::uint64_t trips) {
      return bench::perMinute(trips, watchdog.runs.cycles(), period);
    };

    const std::uint64_t bridge_cycles =
        last.count("sim_bridge") ? last["sim_bridge"].cycles() - fig["sim_bridge"].cycles_warm : 0;
    bool rss_met = true, misses_met = true;
    std::uint64_t all_misses = 0;
    for (const auto& n : names) {
      ProcessFigures& f = fig[n];
      if (last.count(n)) f.misses_end = misses(last[n]), f.cycles_end = last[n].cycles();
      rss_met =
          rss_met && f.rss_end_kb - f.rss_warm_kb < 1024 && f.rss_max_kb - f.rss_warm_kb < 1024;
      all_misses += f.misses_end - f.misses_warm;
    }
    for (const auto& n : names)
      misses_met = misses_met && (fig[n].misses_end - fig[n].misses_warm) <
                                     0.001 * static_cast<double>(bridge_cycles);
    if (json) {
      JsonWriter w(std::cout);
      w.beginObject()
          .key("duration_s")
          .value(duration)
          .key("warmup_s")
          .value(warmup)
          .key("bridge_cycles_after_warmup")
          .value(bridge_cycles);
      w.key("processes").beginObject();
      for (const auto& n : names) {
        const ProcessFigures& f = fig[n];
        w.key(n)
            .beginObject()
            .key("rss_warm_kb")
            .value(f.rss_warm_kb)
            .key("rss_end_kb")
            .value(f.rss_end_kb)
            .key("rss_max_kb")
            .value(f.rss_max_kb);
        w.key("rss_growth_kb")
            .value(f.rss_end_kb - f.rss_warm_kb)
            .key("deadline_misses_after_warmup")
            .value(f.misses_end - f.misses_warm)
            .endObject();
      }
      w.endObject()
          .key("goals")
          .beginObject()
          .key("rss_growth_under_1mb")
          .value(rss_met)
          .key("deadline_misses_under_0_1_percent")
          .value(misses_met);
      w.endObject();
      w.key("watchdog_cycles").value(watchdog_cycles);
      w.key("watchdog_trips").value(static_cast<long>(watchdog.trips));
      w.key("watchdog_trips_per_min").value(perMin(watchdog.trips));
      w.key("safe_torque_cycles").value(static_cast<long>(watchdog.safe_cycles));
      w.key("cycles_without_command").value(static_cast<long>(watchdog.runs.missed()));
      w.key("watchdog_table").beginArray();
      for (int c = 1; c <= 10; ++c)
        w.beginObject()
            .key("watchdog_cycles")
            .value(c)
            .key("trips_per_min")
            .value(perMin(watchdog.runs.trips(c)))
            .endObject();
      w.endArray().endObject();
      std::cout << std::endl;
    } else {
      std::printf("%-18s %12s %12s %12s %12s %16s\n", "process", "RSS warm kB", "RSS end kB",
                  "max kB", "growth kB", "deadline misses");
      for (const auto& n : names) {
        const ProcessFigures& f = fig[n];
        std::printf("%-18s %12ld %12ld %12ld %12ld %16lu\n", n.c_str(), f.rss_warm_kb, f.rss_end_kb,
                    f.rss_max_kb, f.rss_end_kb - f.rss_warm_kb,
                    static_cast<unsigned long>(f.misses_end - f.misses_warm));
      }
      std::printf("bridge cycles after warm-up %lu; all deadline misses %lu (%.3f %% of cycles)\n",
                  static_cast<unsigned long>(bridge_cycles), static_cast<unsigned long>(all_misses),
                  bridge_cycles
                      ? 100.0 * static_cast<double>(all_misses) / static_cast<double>(bridge_cycles)
                      : 0.0);
      std::printf(
          "goals: RSS growth < 1 MB after warm-up: %s; deadline misses < 0.1 %% of cycles in every "
          "process: %s\n",
          rss_met ? "met" : "NOT met", misses_met ? "met" : "NOT met");
      std::printf(
          "watchdog (%d cycles): %lu trips (%.2f per minute), %lu safe-torque cycles, %lu cycles "
          "without a fresh command\n",
          watchdog_cycles, static_cast<unsigned long>(watchdog.trips), perMin(watchdog.trips),
          static_cast<unsigned long>(watchdog.safe_cycles),
          static_cast<unsigned long>(watchdog.runs.missed()));
      std::printf("trips per minute had watchdog_cycles been:");
      for (int c = 1; c <= 10; ++c) std::printf(" %d: %.2f", c, perMin(watchdog.runs.trips(c)));
      std::printf("\n");
    }
    std::fprintf(progress, "logs kept in %s\n", dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard soak: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli

#include "soak_command.hpp"

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/process.hpp"
#include "services/node/realtime.hpp"

namespace tauguard::cli {
namespace {

constexpr const char* kUsage =
    "usage: tauguard soak [--duration S] [--warmup S] [--domain N] [--csv FILE] [--json] [real-time options]\n";
constexpr const char* kHelp =
    "A long real-time run of the whole system: sim_bridge (real time, 1 kHz), collision_server, controller\n"
    "(config/scenes/soak.yaml: Experiment #2's trajectory repeated) and monitor, each its own process.\n"
    "Every second it reads each process's resident memory (VmRSS of /proc/PID/status) and the processes'\n"
    "latency_report counters. After the run it reports, per process, the resident memory at the end of the\n"
    "warm-up, at the end and its growth, and the deadline misses after the warm-up against the bridge's cycles.\n"
    "Goals (issue 7): every process grows by less than 1 MB after warm-up; deadline misses under 0.1 % of cycles.\n"
    "Exits 0 when the run completed (goals met or not: the figures say), 1 if a process died.\n"
    "  --duration S   run length, default 600 (10 minutes)\n"
    "  --warmup S     memory and counters are compared from this time on, default 60\n"
    "  --domain N     DDS domain, default 88\n"
    "  --csv FILE     one row per second: t_s, then the RSS [kB] of each process\n"
    "  --json         the figures as one JSON object\n";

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

std::uint64_t misses(const msg::LatencyReport& r) { return r.deadline_missed_requested() + r.deadline_missed_offered(); }

}  // namespace

int soakMain(int argc, char** argv) {
  double duration = 600, warmup = 60;
  int domain = 88;
  bool json = false;
  std::string csv_path;
  node::RealtimeOptions realtime;
  try {
    realtime = node::realtimeOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n" << kHelp << "\n" << node::realtimeOptionsHelp() << "  (passed on to the four processes)\n";
        return 0;
      } else if (a == "--duration") duration = args.number(1);
      else if (a == "--warmup") warmup = args.number(0);
      else if (a == "--domain") domain = static_cast<int>(args.whole());
      else if (a == "--csv") csv_path = args.value();
      else if (a == "--json") json = true;
      else args.unknown();
    }
    if (warmup >= duration) throw UsageError("--warmup must be shorter than --duration");
  } catch (const std::exception& e) {
    std::cerr << "tauguard soak: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    const std::string bin = node::executableDir();
    const std::string dir = (std::filesystem::temp_directory_path() / ("tauguard-soak-" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(dir);
    const std::string dom = std::to_string(domain);
    const std::string urdf = configDir() + "/robots/justin19.urdf", scene = configDir() + "/scenes/soak.yaml";
    const std::string q0 = "0,0,0,-0.60,1.40,-0.65,1.55,0.85,-0.95,0.25,0.60,1.40,0.65,1.55,-0.85,-0.95,-0.25,0,0";
    const std::vector<std::string> rt = node::realtimeArguments(realtime);

    dds::DdsOptions o;
    o.domain_id = domain;
    o.profiles_file = configDir() + "/dds_profiles.xml";
    dds::Participant participant(o, "soak");
    dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType> reports(participant, "latency_report");

    std::vector<node::ChildProcess> procs;
    auto spawn = [&](const std::string& name, std::vector<std::string> args, bool realtime_process) {
      args.insert(args.begin(), bin + "/tauguard_" + name);
      args.insert(args.end(), {"--domain", dom});
      if (realtime_process) args.insert(args.end(), rt.begin(), rt.end());
      procs.push_back(node::spawnProcess(name, args, dir + "/" + name + ".log"));
    };
    spawn("collision_server", {"--robot", "justin19"}, true);
    spawn("controller", {"--robot", urdf, "--scene", scene}, true);
    // The monitor gets no real-time priority (it must not compete with the control loop), but
    // locked memory if the others have it: its readers' history pools are then resident from
    // the start, and RSS growth means a leak, not a high-water mark of a burst.
    spawn("monitor", realtime.lock_memory ? std::vector<std::string>{"--json", "--lock-memory"} : std::vector<std::string>{"--json"}, false);
    spawn("sim_bridge", {"--robot", urdf, "--q0", q0, "--wait-subscribers", "3", "--steps", std::to_string(static_cast<long>(duration * 1000))}, true);
    const std::vector<std::string> names = {"collision_server", "controller", "monitor", "sim_bridge"};

    std::ofstream csv;
    if (!csv_path.empty()) {
      csv.open(csv_path);
      if (!csv) throw std::runtime_error(csv_path + ": cannot open for writing");
      csv << "t_s";
      for (const auto& n : names) csv << ',' << n << "_rss_kb";
      csv << '\n';
    }
    if (!json) std::printf("soak: %.0f s (warm-up %.0f s) on domain %d, logs in %s\n", duration, warmup, domain, dir.c_str());

    std::map<std::string, msg::LatencyReport> last;
    std::map<std::string, ProcessFigures> fig;
    msg::LatencyReport lr;
    const auto t0 = std::chrono::steady_clock::now();
    bool warm = false, died = false;
    std::string dead;
    auto& bridge = procs.back();
    for (long second = 1; !node::stopRequested(); ++second) {
      std::this_thread::sleep_until(t0 + std::chrono::seconds(second));
      while (reports.take(lr)) last[lr.process().data()] = lr;
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!bridge.running()) break;  // the bridge ran its steps (or died: checked below)
      if (csv.is_open()) csv << t;
      bool bridge_done = false;
      for (std::size_t i = 0; i < procs.size(); ++i) {
        const long kb = residentKb(procs[i].pid);
        if (kb < 0 || !procs[i].running()) {
          if (&procs[i] == &bridge) {
            bridge_done = true;  // its exit code tells below whether it ran its steps
            break;
          }
          died = true;
          dead = names[i];
        }
        ProcessFigures& f = fig[names[i]];
        if (warm) f.rss_max_kb = std::max(f.rss_max_kb, kb);
        f.rss_end_kb = kb;
        if (csv.is_open()) csv << ',' << kb;
      }
      if (csv.is_open()) csv << '\n';
      if (died || bridge_done) break;
      if (!warm && t >= warmup) {
        warm = true;
        for (const auto& n : names) {
          fig[n].rss_warm_kb = fig[n].rss_max_kb = fig[n].rss_end_kb;
          if (last.count(n)) fig[n].misses_warm = misses(last[n]), fig[n].cycles_warm = last[n].cycles();
        }
      }
      if (!json && second % 60 == 0) {
        std::printf("  t=%4.0f s:", t);
        for (const auto& n : names) std::printf("  %s %ld kB", n.c_str(), fig[n].rss_end_kb);
        std::printf("\n");
        std::fflush(stdout);
      }
    }
    node::waitProcess(bridge, std::chrono::seconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the last reports (1 Hz)
    while (reports.take(lr)) last[lr.process().data()] = lr;
    for (auto it = procs.rbegin(); it != procs.rend(); ++it) node::stopProcess(*it, SIGINT, std::chrono::seconds(10));
    for (std::size_t i = 0; i + 1 < procs.size(); ++i)
      if (procs[i].exit_code != 0 && !died) died = true, dead = names[i];
    if (bridge.exit_code != 0 && !died) died = true, dead = "sim_bridge";
    if (died) {
      std::cerr << "tauguard soak: " << dead << " stopped during the run (logs in " << dir << ")\n";
      return 1;
    }
    if (!warm) throw std::runtime_error("the run ended before the warm-up did");

    const std::uint64_t bridge_cycles = last.count("sim_bridge") ? last["sim_bridge"].cycles() - fig["sim_bridge"].cycles_warm : 0;
    bool rss_met = true, misses_met = true;
    std::uint64_t all_misses = 0;
    for (const auto& n : names) {
      ProcessFigures& f = fig[n];
      if (last.count(n)) f.misses_end = misses(last[n]), f.cycles_end = last[n].cycles();
      rss_met = rss_met && f.rss_end_kb - f.rss_warm_kb < 1024 && f.rss_max_kb - f.rss_warm_kb < 1024;
      all_misses += f.misses_end - f.misses_warm;
    }
    for (const auto& n : names) misses_met = misses_met && (fig[n].misses_end - fig[n].misses_warm) < 0.001 * static_cast<double>(bridge_cycles);
    if (json) {
      JsonWriter w(std::cout);
      w.beginObject().key("duration_s").value(duration).key("warmup_s").value(warmup).key("bridge_cycles_after_warmup").value(bridge_cycles);
      w.key("processes").beginObject();
      for (const auto& n : names) {
        const ProcessFigures& f = fig[n];
        w.key(n).beginObject().key("rss_warm_kb").value(f.rss_warm_kb).key("rss_end_kb").value(f.rss_end_kb).key("rss_max_kb").value(f.rss_max_kb);
        w.key("rss_growth_kb").value(f.rss_end_kb - f.rss_warm_kb).key("deadline_misses_after_warmup").value(f.misses_end - f.misses_warm).endObject();
      }
      w.endObject().key("goals").beginObject().key("rss_growth_under_1mb").value(rss_met).key("deadline_misses_under_0_1_percent").value(misses_met);
      w.endObject().endObject();
      std::cout << std::endl;
    } else {
      std::printf("%-18s %12s %12s %12s %12s %16s\n", "process", "RSS warm kB", "RSS end kB", "max kB", "growth kB", "deadline misses");
      for (const auto& n : names) {
        const ProcessFigures& f = fig[n];
        std::printf("%-18s %12ld %12ld %12ld %12ld %16lu\n", n.c_str(), f.rss_warm_kb, f.rss_end_kb, f.rss_max_kb, f.rss_end_kb - f.rss_warm_kb,
                    static_cast<unsigned long>(f.misses_end - f.misses_warm));
      }
      std::printf("bridge cycles after warm-up %lu; all deadline misses %lu (%.3f %% of cycles)\n", static_cast<unsigned long>(bridge_cycles),
                  static_cast<unsigned long>(all_misses), bridge_cycles ? 100.0 * static_cast<double>(all_misses) / static_cast<double>(bridge_cycles) : 0.0);
      std::printf("goals: RSS growth < 1 MB after warm-up: %s; deadline misses < 0.1 %% of cycles in every process: %s\n", rss_met ? "met" : "NOT met",
                  misses_met ? "met" : "NOT met");
    }
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard soak: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli

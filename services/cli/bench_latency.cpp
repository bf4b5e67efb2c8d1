#include "bench_latency.hpp"

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/process.hpp"

namespace tauguard::cli {
namespace {

constexpr const char* kUsage = "usage: tauguard bench latency [--duration S] [--pingpong-count N] [--domain N] [--json]\n";
constexpr const char* kHelp =
    "End-to-end latency of the services at 1 kHz in real time, against a raw Fast DDS ping-pong in the same run.\n"
    "1. Baseline: tauguard_pingpong, two processes, the control streams' QoS profiles and message types, N round\n"
    "   trips at 1 kHz (default 10000).\n"
    "2. The pipeline: sim_bridge (real time), collision_server and controller (the Exp. #2 scene) for S seconds\n"
    "   (default 60); the bridge measures state stamped -> command received on its own clock over the whole run.\n"
    "Goals (issue 5): p50 <= 1.3 x (1.5 x raw round trip p50) (three one-way hops), p99 <= 1 ms, < 0.1 % of cycles\n"
    "over 1 ms. Prints the figures (--json: one object) and exits 0 whether or not the goals are met.\n";

struct Stats {
  double p50 = 0, p99 = 0, max = 0;
  long count = 0, over_1ms = 0;
};

}  // namespace

int benchLatencyMain(int argc, char** argv) {
  double duration = 60;
  long pp_count = 10000;
  int domain = 150 + static_cast<int>(::getpid() % 50);
  bool json = false;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n" << kHelp;
        return 0;
      } else if (a == "--duration") duration = args.number();
      else if (a == "--pingpong-count") pp_count = args.whole();
      else if (a == "--domain") domain = static_cast<int>(args.number());
      else if (a == "--json") json = true;
      else args.unknown();
    }
    if (!(duration > 0) || pp_count < 100) throw UsageError("--duration must be > 0 and --pingpong-count >= 100");
  } catch (const UsageError& e) {
    std::cerr << "tauguard bench latency: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    const std::string bin = node::executableDir();
    const std::string dir = (std::filesystem::temp_directory_path() / ("tauguard-bench-latency-" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(dir);
    const std::string dom = std::to_string(domain);

    // 1. Raw ping-pong.
    if (!json) std::printf("raw Fast DDS ping-pong, %ld round trips at 1 kHz ...\n", pp_count);
    auto pong = node::spawnProcess("pong", {bin + "/tauguard_pingpong", "--role", "pong", "--domain", dom}, dir + "/pong.log");
    const std::string ping_out = dir + "/ping.json";
    auto ping = node::spawnProcess("ping", {bin + "/tauguard_pingpong", "--role", "ping", "--count", std::to_string(pp_count), "--domain", dom}, ping_out);
    node::waitProcess(ping, std::chrono::seconds(static_cast<long>(pp_count / 1000) + 120));
    node::stopProcess(pong, SIGINT, std::chrono::seconds(5));
    if (ping.exit_code != 0) throw std::runtime_error("ping-pong failed: see " + ping_out);
    std::ifstream pin(ping_out);
    std::stringstream ps;
    ps << pin.rdbuf();
    const YAML::Node pj = YAML::Load(ps.str().substr(ps.str().find('{')));
    Stats raw{pj["p50_us"].as<double>(), pj["p99_us"].as<double>(), pj["max_us"].as<double>(), pj["count"].as<long>(), 0};
    const long raw_lost = pj["lost"].as<long>();

    // 2. The pipeline.
    if (!json) std::printf("services pipeline, %.0f s at 1 kHz in real time ...\n", duration);
    dds::DdsOptions o;
    o.domain_id = domain;
    o.profiles_file = configDir() + "/dds_profiles.xml";
    dds::Participant participant(o, "bench");
    dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType> reports(participant, "latency_report");
    const std::string urdf = configDir() + "/robots/justin19.urdf", scene = configDir() + "/scenes/exp2.yaml";
    const std::string q0 = "0,0,0,-0.60,1.40,-0.65,1.55,0.85,-0.95,0.25,0.60,1.40,0.65,1.55,-0.85,-0.95,-0.25,0,0";
    std::vector<node::ChildProcess> procs;
    procs.push_back(node::spawnProcess("collision_server", {bin + "/tauguard_collision_server", "--robot", "justin19", "--domain", dom}, dir + "/cs.log"));
    procs.push_back(node::spawnProcess("controller", {bin + "/tauguard_controller", "--robot", urdf, "--scene", scene, "--domain", dom}, dir + "/ctrl.log"));
    procs.push_back(node::spawnProcess("sim_bridge", {bin + "/tauguard_sim_bridge", "--robot", urdf, "--q0", q0, "--wait-subscribers", "2", "--steps",
                                                      std::to_string(static_cast<long>(duration * 1000)), "--domain", dom},
                                       dir + "/bridge.log"));
    std::map<std::string, msg::LatencyReport> last;
    msg::LatencyReport lr;
    auto& bridge = procs.back();
    while (!node::stopRequested() && !node::waitProcess(bridge, std::chrono::milliseconds(100)))
      while (reports.take(lr)) last[lr.process().data()] = lr;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    while (reports.take(lr)) last[lr.process().data()] = lr;
    for (auto it = procs.rbegin(); it != procs.rend(); ++it) node::stopProcess(*it, SIGINT, std::chrono::seconds(5));
    if (!last.count("sim_bridge")) throw std::runtime_error("no latency report from sim_bridge (logs in " + dir + ")");
    const msg::LatencyReport& br = last["sim_bridge"];
    Stats e2e;
    for (std::size_t s = 0; s < br.n_stages(); ++s)
      if (std::string(br.stages()[s].name().data()) == "e2e_all")
        e2e = {br.stages()[s].p50_us(), br.stages()[s].p99_us(), br.stages()[s].max_us(), static_cast<long>(br.stages()[s].count()),
               static_cast<long>(br.stages()[s].over_1ms())};
    long deadline = 0;
    for (const auto& [name, r] : last) deadline += static_cast<long>(r.deadline_missed_requested() + r.deadline_missed_offered());
    const long cycles = static_cast<long>(br.cycles());
    const double bound_p50 = 1.3 * 1.5 * raw.p50;
    const double over_fraction = cycles ? static_cast<double>(e2e.over_1ms + (cycles - e2e.count)) / static_cast<double>(cycles) : 1.0;
    if (json) {
      JsonWriter w(std::cout);
      w.beginObject().key("raw_round_trip_us").beginObject().key("p50").value(raw.p50).key("p99").value(raw.p99).key("max").value(raw.max);
      w.key("count").value(raw.count).key("lost").value(raw_lost).endObject();
      w.key("e2e_us").beginObject().key("p50").value(e2e.p50).key("p99").value(e2e.p99).key("max").value(e2e.max).key("count").value(e2e.count);
      w.key("over_1ms").value(e2e.over_1ms).endObject();
      w.key("cycles").value(cycles).key("cycles_without_command").value(cycles - e2e.count).key("fraction_over_1ms").value(over_fraction);
      w.key("deadline_missed").value(deadline).key("bridge_overruns").value(static_cast<long>(br.overruns()));
      w.key("goals").beginObject().key("p50_bound_us").value(bound_p50).key("p50_met").value(e2e.p50 <= bound_p50);
      w.key("p99_met").value(e2e.p99 <= 1000.0).key("over_1ms_met").value(over_fraction < 0.001).endObject().endObject();
      std::cout << std::endl;
    } else {
      std::printf("raw round trip      p50 %8.1f us  p99 %8.1f us  max %8.1f us  (%ld, %ld lost)\n", raw.p50, raw.p99, raw.max, raw.count, raw_lost);
      std::printf("end-to-end          p50 %8.1f us  p99 %8.1f us  max %8.1f us  (%ld commands in %ld cycles)\n", e2e.p50, e2e.p99, e2e.max, e2e.count,
                  cycles);
      std::printf("goals: p50 <= %.1f us (1.3 x 1.5 x raw p50): %s; p99 <= 1000 us: %s; cycles over 1 ms or unanswered %.3f %% (< 0.1 %%): %s\n",
                  bound_p50, e2e.p50 <= bound_p50 ? "met" : "NOT met", e2e.p99 <= 1000 ? "met" : "NOT met", over_fraction * 100,
                  over_fraction < 0.001 ? "met" : "NOT met");
      std::printf("deadline misses (all processes) %ld, bridge overruns %lu\n", deadline, static_cast<unsigned long>(br.overruns()));
    }
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard bench latency: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli

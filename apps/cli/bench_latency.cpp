#include "bench_latency.hpp"

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "apps/launch/launcher.hpp"
#include "apps/launch/security_setup.hpp"
#include "apps/launch/system_recorder.hpp"
#include "services/collision/collision_model.hpp"
#include "controller/scene.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"

namespace tauguard::cli {
namespace {

constexpr const char* kUsage =
    "usage: tauguard bench latency [--duration S] [--pingpong-count N] [--domain N] [--security "
    "DIR | --compare-security DIR | --insecure] [--json]\n";
constexpr const char* kHelp =
    "End-to-end latency of the services at 1 kHz in real time, against a raw Fast DDS ping-pong in "
    "the same run.\n"
    "1. Baseline: tauguard_pingpong, two processes, the control streams' QoS profiles and message "
    "types, N round\n"
    "   trips at 1 kHz (default 10000).\n"
    "2. The pipeline: sim_bridge (real time), collision_server and controller (the Exp. #2 scene) "
    "for S seconds\n"
    "   (default 60); the bridge measures state stamped -> command received on its own clock over "
    "the whole run.\n"
    "Goals (issue 5): p50 <= 1.3 x (1.5 x raw round trip p50) (three one-way hops), p99 <= 1 ms, < "
    "0.1 % of cycles\n"
    "over 1 ms. Prints the figures (--json: one object) and exits 0 whether or not the goals are "
    "met.\n"
    "DDS Security is on by default (every process its own identity, the benchmark's reader the "
    "monitor's),\n"
    "with the credentials of TAUGUARD_SECURITY_DIR or the private folder generated on first use\n"
    "(apps/launch/security_setup.hpp, docs/security.md).\n"
    "  --security DIR           the credentials of scripts/make_security.sh DIR\n"
    "  --insecure               without DDS Security (a warning)\n"
    "  --compare-security DIR   everything twice, without then with security, and the cost "
    "(docs/security.md);\n"
    "                           --json: {plain, secured, security_cost_us}\n";

struct Stats {
  double p50 = 0, p99 = 0, max = 0;
  long count = 0, over_1ms = 0;
};

/// One benchmark run (ping-pong, then the pipeline) and its figures.
struct Run {
  bool secured = false;
  Stats raw, e2e;
  long raw_lost = 0, cycles = 0, deadline = 0, overruns = 0;
  double bound_p50 = 0, over_fraction = 1;
};

Run runOnce(double duration, long pp_count, int domain, const std::string& security, bool quiet) {
  Run run;
  run.secured = !security.empty();
  const char* tag = run.secured ? " (DDS Security on)" : "";
  std::FILE* progress = quiet ? stderr : stdout;
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  const std::string scene_path = configDir() + "/scenes/exp2.yaml";
  const controller::Scene scene = controller::loadScene(scene_path, setup.model.nv);
  const double period = bridge::loadBridgeConfig(configDir() + "/bridge.yaml").period;

  // This process's reader of latency_report (with security: the monitor's identity, which
  // reads latency_report and publishes nothing), subscribed before anything starts.
  dds::DdsOptions o;
  o.domain_id = domain;
  o.profiles_file = configDir() + "/dds_profiles.xml";
  o.security_dir = security;
  o.security_identity = "monitor";
  dds::Participant participant(o, "bench");
  node::RecordedStreams streams;
  streams.joint_state = streams.torque_command = false;
  node::SystemRecorder rec(participant, static_cast<std::uint32_t>(setup.model.nv), streams);
  launch::SystemOptions so;
  so.domain = domain;
  so.security_dir = security;
  so.log_dir =
      (std::filesystem::temp_directory_path() /
       ("tauguard-bench-latency-" + std::to_string(::getpid()) + (run.secured ? "-secured" : "")))
          .string();
  so.stop_timeout = std::chrono::seconds(5);

  // 1. Raw ping-pong: pong serves, ping's round trips end the run.
  std::fprintf(progress, "raw Fast DDS ping-pong%s, %ld round trips at 1 kHz ...\n", tag, pp_count);
  std::fflush(progress);
  std::string ping_log;
  {
    launch::Launcher launcher(so);
    launch::RunPlan plan;
    plan.services = {launch::silent(launch::service("pong", {"--role", "pong"}))};
    plan.services[0].program = "pingpong";
    plan.driver = launch::silent(
        launch::service("ping", {"--role", "ping", "--count", std::to_string(pp_count)}));
    plan.driver.program = "pingpong";
    plan.max_wall_s = static_cast<double>(pp_count) / 1000.0 + 120;
    const launch::RunOutcome outcome = launch::runSystem(launcher, rec, plan);
    if (!outcome.ok()) throw std::runtime_error("ping-pong failed: " + outcome.describe());
    ping_log = launcher.path("ping.log");
  }
  std::ifstream pin(ping_log);
  std::stringstream ps;
  ps << pin.rdbuf();
  const std::size_t brace = ps.str().find('{');
  if (brace == std::string::npos)
    throw std::runtime_error("ping-pong printed no result: see " + ping_log);
  const YAML::Node pj = YAML::Load(ps.str().substr(brace));
  run.raw = {pj["p50_us"].as<double>(), pj["p99_us"].as<double>(), pj["max_us"].as<double>(),
             pj["count"].as<long>(), 0};
  run.raw_lost = pj["lost"].as<long>();

  // 2. The pipeline.
  std::fprintf(progress, "services pipeline%s, %.0f s at 1 kHz in real time ...\n", tag, duration);
  std::fflush(progress);
  {
    launch::Launcher launcher(so);
    launch::RunPlan plan;
    plan.services = {
        launch::service("collision_server", {"--robot", "justin19"}),
        launch::service("controller", {"--robot", setup.urdf_path, "--scene", scene_path,
                                       "--period", launch::joinNumbers({period})})};
    // The bridge waits for the joint_state readers of the collision server and the controller.
    plan.driver =
        launch::service("sim_bridge", {"--robot", setup.urdf_path, "--q0",
                                       launch::joinNumbers(scene.q0), "--wait-subscribers", "2",
                                       "--steps", std::to_string(std::lround(duration / period))});
    // Discovery (with security, a participant handshake) must complete within 120 s.
    plan.discovery_timeout = std::chrono::seconds(120);
    plan.max_wall_s = duration + 120;
    const launch::RunOutcome outcome = launch::runSystem(launcher, rec, plan);
    if (!outcome.ok())
      throw std::runtime_error(std::string("the pipeline run failed") + tag + ": " +
                               outcome.describe());
  }
  const std::map<std::string, msg::LatencyReport> last = rec.reports();
  if (!last.count("sim_bridge"))
    throw std::runtime_error("no latency report from sim_bridge (logs in " + so.log_dir + ")");
  const msg::LatencyReport& br = last.at("sim_bridge");
  for (std::size_t s = 0; s < br.n_stages(); ++s)
    if (std::string(br.stages()[s].name().data()) == "e2e_all")
      run.e2e = {br.stages()[s].p50_us(), br.stages()[s].p99_us(), br.stages()[s].max_us(),
                 static_cast<long>(br.stages()[s].count()),
                 static_cast<long>(br.stages()[s].over_1ms())};
  for (const auto& [name, r] : last)
    run.deadline += static_cast<long>(r.deadline_missed_requested() + r.deadline_missed_offered());
  run.cycles = static_cast<long>(br.cycles());
  run.overruns = static_cast<long>(br.overruns());
  run.bound_p50 = 1.3 * 1.5 * run.raw.p50;
  run.over_fraction = run.cycles
                          ? static_cast<double>(run.e2e.over_1ms + (run.cycles - run.e2e.count)) /
                                static_cast<double>(run.cycles)
                          : 1.0;
  std::error_code ec;
  std::filesystem::remove_all(so.log_dir, ec);
  return run;
}

void writeJson(JsonWriter& w, const Run& r) {
  w.beginObject().key("security").value(r.secured);
  w.key("raw_round_trip_us")
      .beginObject()
      .key("p50")
      .value(r.raw.p50)
      .key("p99")
      .value(r.raw.p99)
      .key("max")
      .value(r.raw.max);
  w.key("count").value(r.raw.count).key("lost").value(r.raw_lost).endObject();
  w.key("e2e_us")
      .beginObject()
      .key("p50")
      .value(r.e2e.p50)
      .key("p99")
      .value(r.e2e.p99)
      .key("max")
      .value(r.e2e.max)
      .key("count")
      .value(r.e2e.count);
  w.key("over_1ms").value(r.e2e.over_1ms).endObject();
  w.key("cycles")
      .value(r.cycles)
      .key("cycles_without_command")
      .value(r.cycles - r.e2e.count)
      .key("fraction_over_1ms")
      .value(r.over_fraction);
  w.key("deadline_missed").value(r.deadline).key("bridge_overruns").value(r.overruns);
  w.key("goals")
      .beginObject()
      .key("p50_bound_us")
      .value(r.bound_p50)
      .key("p50_met")
      .value(r.e2e.p50 <= r.bound_p50);
  w.key("p99_met")
      .value(r.e2e.p99 <= 1000.0)
      .key("over_1ms_met")
      .value(r.over_fraction < 0.001)
      .endObject()
      .endObject();
}

void printText(const Run& r) {
  if (r.secured) std::printf("-- with DDS Security --\n");
  std::printf("raw round trip      p50 %8.1f us  p99 %8.1f us  max %8.1f us  (%ld, %ld lost)\n",
              r.raw.p50, r.raw.p99, r.raw.max, r.raw.count, r.raw_lost);
  std::printf(
      "end-to-end          p50 %8.1f us  p99 %8.1f us  max %8.1f us  (%ld commands in %ld "
      "cycles)\n",
      r.e2e.p50, r.e2e.p99, r.e2e.max, r.e2e.count, r.cycles);
  std::printf(
      "goals: p50 <= %.1f us (1.3 x 1.5 x raw p50): %s; p99 <= 1000 us: %s; cycles over 1 ms or "
      "unanswered %.3f %% (< 0.1 %%): %s\n",
      r.bound_p50, r.e2e.p50 <= r.bound_p50 ? "met" : "NOT met",
      r.e2e.p99 <= 1000 ? "met" : "NOT met", r.over_fraction * 100,
      r.over_fraction < 0.001 ? "met" : "NOT met");
  std::printf("deadline misses (all processes) %ld, bridge overruns %ld\n", r.deadline, r.overruns);
}

}  // namespace

int benchLatencyMain(int argc, char** argv) {
  double duration = 60;
  long pp_count = 10000;
  int domain = 150 + static_cast<int>(::getpid() % 50);
  bool json = false, compare = false;
  std::string security;
  bool insecure = false;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n" << kHelp;
        return 0;
      } else if (a == "--duration")
        duration = args.number();
      else if (a == "--pingpong-count")
        pp_count = args.whole();
      else if (a == "--domain")
        domain = static_cast<int>(args.number());
      else if (a == "--security" || a == "--compare-security") {
        if (!security.empty())
          throw UsageError("give one of --security and --compare-security, once");
        compare = a == "--compare-security";
        security = args.value();
      } else if (a == "--insecure")
        insecure = true;
      else if (a == "--json")
        json = true;
      else
        args.unknown();
    }
    if (compare && insecure) throw UsageError("--compare-security and --insecure contradict");
    if (!(duration > 0) || pp_count < 100)
      throw UsageError("--duration must be > 0 and --pingpong-count >= 100");
  } catch (const UsageError& e) {
    std::cerr << "tauguard bench latency: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    if (!compare) {  // on by default: --insecure (warned) or the default credentials
      launch::SecurityChoice choice;
      choice.insecure = insecure;
      choice.dir = security;
      security = launch::resolveSecurity(choice, "tauguard bench latency", std::cerr);
    }
    if (!security.empty()) {
      security = std::filesystem::absolute(security).string();
      for (const char* id : {"sim_bridge", "collision_server", "controller", "monitor",
                             "pingpong_ping", "pingpong_pong"})
        dds::securityFiles(security, id);  // fail now, naming the missing file, not in a child
    }
    std::vector<Run> runs;
    if (compare || security.empty()) runs.push_back(runOnce(duration, pp_count, domain, "", json));
    if (!security.empty()) runs.push_back(runOnce(duration, pp_count, domain, security, json));
    if (json) {
      JsonWriter w(std::cout);
      if (!compare) {
        writeJson(w, runs.front());
      } else {
        w.beginObject().key("plain");
        writeJson(w, runs[0]);
        w.key("secured");
        writeJson(w, runs[1]);
        w.key("security_cost_us").beginObject();
        w.key("raw_round_trip_p50")
            .value(runs[1].raw.p50 - runs[0].raw.p50)
            .key("raw_round_trip_p99")
            .value(runs[1].raw.p99 - runs[0].raw.p99);
        w.key("e2e_p50")
            .value(runs[1].e2e.p50 - runs[0].e2e.p50)
            .key("e2e_p99")
            .value(runs[1].e2e.p99 - runs[0].e2e.p99);
        w.endObject().endObject();
      }
      std::cout << std::endl;
    } else {
      for (const Run& r : runs) printText(r);
      if (compare)
        std::printf(
            "security cost: raw round trip p50 %+.1f us, p99 %+.1f us; end-to-end p50 %+.1f us, "
            "p99 %+.1f us\n",
            runs[1].raw.p50 - runs[0].raw.p50, runs[1].raw.p99 - runs[0].raw.p99,
            runs[1].e2e.p50 - runs[0].e2e.p50, runs[1].e2e.p99 - runs[0].e2e.p99);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard bench latency: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli

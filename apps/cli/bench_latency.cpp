#include "bench_latency.hpp"

#include <signal.h>
#include <sys/socket.h>
#include <netinet/in.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "apps/bench/round_trip.hpp"
#include "apps/launch/launcher.hpp"
#include "apps/launch/cpu_plan.hpp"
#include "apps/launch/security_setup.hpp"
#include "apps/launch/system_recorder.hpp"
#include "services/collision/collision_model.hpp"
#include "controller/scene.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "robot_bridge/bridge_core.hpp"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/process.hpp"

namespace tauguard::cli {
namespace {

constexpr const char* kUsage =
    "usage: tauguard bench latency [--duration S] [--block S] [--domain N] [--security DIR | "
    "--compare-security DIR | --insecure] [--compare-viz [--viz-idle] [--viz-parts LIST]] "
    "[--loop-cpu N] [--json]\n";
constexpr const char* kHelp =
    "End-to-end latency of the services at 1 kHz in real time against the transports alone, in "
    "the same run\n"
    "(docs/latency.md). The run is round(S / 2B) blocks (default S 60, B 5: 6 blocks); each block "
    "runs, B seconds\n"
    "each, one after the other:\n"
    "  1. the bare UDP ping-pong (tauguard_pingpong --transport udp): the physical reference,\n"
    "  2. the Fast DDS ping-pong (tauguard_pingpong): the control streams' QoS profiles and "
    "message types,\n"
    "     the pong answering in Fast DDS's receive thread (the fastest variant measured),\n"
    "  3. the pipeline: sim_bridge (real time), collision_server and controller (the Exp. #2 "
    "scene); the bridge\n"
    "     measures state stamped -> command received on its own clock.\n"
    "Both ping-pongs wait, like the bridge, up to its command budget for each answer and count "
    "the watchdog\n"
    "trips a bridge with watchdog_cycles (config/bridge.yaml) would have had on that transport "
    "alone.\n"
    "Per block: the ratios Fast DDS / UDP p50, e2e / Fast DDS p50 and p99; the goals use their "
    "medians over the\n"
    "blocks, so that a drift of the shared machine hits both sides:\n"
    "  Fast DDS p50 <= 3 x UDP p50;  e2e p50 <= 1.15 x Fast DDS p50;  e2e p99 <= 1.3 x Fast DDS "
    "p99;\n"
    "  states never answered <= 2 x the ping-pong's lost fraction;\n"
    "  the pipeline's watchdog trips per minute <= 1.5 x the Fast DDS ping-pong's.\n"
    "Prints the figures (--json: one object) and exits 0 whether or not the goals are met.\n"
    "DDS Security is on by default (every process its own identity, the benchmark's reader the "
    "monitor's),\n"
    "with the credentials of TAUGUARD_SECURITY_DIR or the private folder generated on first use\n"
    "(apps/launch/security_setup.hpp, docs/security.md).\n"
    "  --duration S             total of the Fast DDS ping-pong and pipeline time (default 60)\n"
    "  --block S                one block's length of each part (default 5)\n"
    "  --domain N               DDS domain (default 150 + pid % 50)\n"
    "  --security DIR           every run with DDS Security (credentials of "
    "scripts/make_security.sh DIR: every\n"
    "                           process its own identity, the benchmark's reader the monitor's)\n"
    "  --insecure               without DDS Security (a warning)\n"
    "  --compare-security DIR   everything twice, without then with security, and the cost "
    "(docs/security.md);\n"
    "                           --json: {plain, secured, security_cost_us}\n"
    "  --compare-viz            each block's pipeline twice, in alternating order: as above, and "
    "with the viewer\n"
    "                           connected and recording on (tauguard_viz --record, a "
    "tauguard_viz_client subscribed\n"
    "                           to every channel); the e2e p50 and p99 "
    "with / without\n"
    "                           (medians over the blocks of the per-block ratios); issue 15's "
    "goal: within 5 %\n"
    "                           (--json: viz_cost). The three run at nice 10 (their default; "
    "the client: a\n"
    "                           viewer elsewhere would not compete at all)\n"
    "  --viz-idle               the three as SCHED_IDLE instead of nice 10\n"
    "  --viz-parts LIST         which of viz,client,record run in that leg (default all three: "
    "where the cost is;\n"
    "                           with viz, the recording is tauguard_viz --record, on the viewer's "
    "participant)\n"
    "  --loop-cpu N             the CPU plan of apps/launch/cpu_plan.hpp: the bridge and the "
    "controller on CPU N,\n"
    "                           the other processes on the other CPUs; the ping-pongs' two ends on "
    "N too, so the\n"
    "                           baselines are placed like the loop (default: the scheduler places "
    "everything)\n";

/// One ping-pong block's figures, as tauguard_pingpong prints them.
struct Ping {
  double p50 = 0, p99 = 0, max = 0;
  long cycles = 0, count = 0, lost = 0, late_or_lost = 0;
  latency::MissRuns watchdog, late;
};

/// One pipeline block's figures.
struct Pipeline {
  double p50 = 0, p99 = 0, max = 0;
  long answered = 0, over_1ms = 0, cycles = 0, overruns = 0;
  long trips = 0, safe_cycles = 0;  ///< the bridge's own counts (its log)
  latency::MissRuns runs;           ///< the bridge's runs of missed cycles (its log)
};

struct Block {
  Ping udp, dds;
  Pipeline pipe;
  Pipeline pipe_viz;           ///< --compare-viz: the same pipeline with viewer and recorder
  long viz_frames = 0;         ///< frames the viewer's client received in that leg
  long recorded_messages = 0;  ///< messages the recorder wrote in that leg
  bench::BlockFigures figures() const {
    bench::BlockFigures f;
    f.udp_p50 = udp.p50, f.udp_p99 = udp.p99;
    f.dds_p50 = dds.p50, f.dds_p99 = dds.p99;
    f.e2e_p50 = pipe.p50, f.e2e_p99 = pipe.p99;
    return f;
  }
};

/// The whole run and its summary.
struct Run {
  bool secured = false;
  double period = 0.001;
  int watchdog_cycles = 3;
  std::vector<Block> blocks;
  Ping udp_total, dds_total;  ///< runs and counts summed over blocks (quantiles: medians)
  Pipeline pipe_total;
  double ratio_dds_udp = 0, ratio_e2e_p50 = 0, ratio_e2e_p99 = 0;
  double unanswered_fraction = 0, lost_fraction = 0;
  double dds_trips_per_min = 0, late_runs_per_min = 0, pipe_trips_per_min = 0;
  bool compare_viz = false;
  Pipeline pipe_viz_total;  ///< --compare-viz: quantiles medians over blocks, counts summed
  double viz_ratio_p50 = 0, viz_ratio_p99 = 0;  ///< medians of with / without, per block
  launch::CpuPlan cpus;                         ///< where the processes ran (--loop-cpu)
};

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Ping readPing(const std::string& log) {
  const std::string text = readAll(log);
  const std::size_t brace = text.rfind('{');  // logs are appended to, block after block
  if (brace == std::string::npos)
    throw std::runtime_error("ping-pong printed no result: see " + log);
  const YAML::Node j = YAML::Load(text.substr(brace));
  Ping p;
  p.p50 = j["p50_us"].as<double>();
  p.p99 = j["p99_us"].as<double>();
  p.max = j["max_us"].as<double>();
  p.cycles = j["cycles"].as<long>();
  p.count = j["count"].as<long>();
  p.lost = j["lost"].as<long>();
  p.late_or_lost = j["late_or_lost"].as<long>();
  p.watchdog = latency::MissRuns::parse(j["watchdog_runs"].as<std::string>());
  p.late = latency::MissRuns::parse(j["late_runs"].as<std::string>());
  return p;
}

/// A port free on loopback now (the kernel's choice) for a socket of \p type: SOCK_DGRAM for
/// the UDP ping-pong, SOCK_STREAM for the viewer.
int freeLoopbackPort(int type) {
  const int fd = ::socket(AF_INET, type, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  if (fd >= 0) ::close(fd);
  if (!ok)
    throw std::runtime_error(std::string("no free ") + (type == SOCK_DGRAM ? "UDP" : "TCP") +
                             " port on loopback");
  return ntohs(a.sin_port);
}

/// The last number after \p key in \p text (-1 if none).
long lastNumberAfter(const std::string& text, const std::string& key) {
  const std::size_t at = text.rfind(key);
  if (at == std::string::npos) return -1;
  return std::strtol(text.c_str() + at + key.size(), nullptr, 10);
}

Run runOnce(double duration, double block_s, int domain, const std::string& security, bool quiet,
            bool compare_viz, bool viz_idle, const std::string& viz_parts,
            const launch::CpuPlan& cpus) {
  const auto part = [&](const char* p) { return viz_parts.find(p) != std::string::npos; };
  Run run;
  run.compare_viz = compare_viz;
  run.cpus = cpus;
  run.secured = !security.empty();
  const char* tag = run.secured ? " (DDS Security on)" : "";
  std::FILE* progress = quiet ? stderr : stdout;
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  const std::string scene_path = configDir() + "/scenes/exp2.yaml";
  const controller::Scene scene = controller::loadScene(scene_path, setup.model.nv);
  const bridge::BridgeConfig bridge_config = bridge::loadBridgeConfig(configDir() + "/bridge.yaml");
  run.period = bridge_config.period;
  run.watchdog_cycles = bridge_config.watchdog_cycles;
  const int n_blocks = bench::blockCount(duration, block_s);
  const long per_block = std::lround(block_s / run.period);
  const std::vector<std::string> ping_cycle = {
      "--count",   std::to_string(per_block),
      "--period",  launch::joinNumbers({run.period}),
      "--budget",  launch::joinNumbers({bridge_config.command_budget}),
      "--max-age", std::to_string(bridge_config.max_command_age_cycles)};

  // This process's reader of latency_report (with security: the monitor's identity, which
  // reads latency_report and publishes nothing), subscribed before anything starts.
  const dds::DdsOptions o = launch::recorderOptions(domain, security);
  node::RecordedStreams streams;
  streams.joint_state = streams.torque_command = false;
  // Recreated by the launcher's discovery wait when its handshake with a service stalls.
  dds::Recreatable<launch::RecorderParts> rec("the benchmark's recorder", [&](int) {
    return std::make_unique<launch::RecorderParts>(
        o, "bench", static_cast<std::uint32_t>(setup.model.nv), streams);
  });
  launch::SystemOptions so;
  so.domain = domain;
  so.security_dir = security;
  so.log_dir =
      (std::filesystem::temp_directory_path() /
       ("tauguard-bench-latency-" + std::to_string(::getpid()) + (run.secured ? "-secured" : "")))
          .string();
  so.stop_timeout = std::chrono::seconds(5);

  auto pingPong = [&](bool udp) {
    launch::Launcher launcher(so);
    launch::RunPlan plan;
    std::vector<std::string> common;
    if (udp) common = {"--transport", "udp", "--port", std::to_string(freeLoopbackPort(SOCK_DGRAM))};
    std::vector<std::string> pong = common, ping = common;
    pong.insert(pong.end(), {"--role", "pong"});
    ping.insert(ping.end(), {"--role", "ping"});
    ping.insert(ping.end(), ping_cycle.begin(), ping_cycle.end());
    const std::string side = udp ? "udp_" : "dds_";
    plan.services = {launch::silent(launch::service(side + "pong", pong))};
    plan.services[0].program = "pingpong";
    plan.services[0].dds = !udp;
    plan.driver = launch::silent(launch::service(side + "ping", ping));
    plan.driver.program = "pingpong";
    plan.driver.dds = !udp;
    plan.max_wall_s = block_s + 240;  // discovery (120 s at most) and the block
    cpus.place(plan);
    const launch::RunOutcome outcome = launch::runSystem(launcher, rec, plan);
    if (!outcome.ok())
      throw std::runtime_error(std::string(udp ? "the UDP" : "the Fast DDS") +
                               " ping-pong failed: " + outcome.describe());
    return readPing(launcher.path(side + "ping.log"));
  };

  // with_viz: the viewer (tauguard_viz), its client subscribed to every channel and the
  // recorder (tauguard record, every topic) run beside the pipeline.
  long viz_frames = 0, recorded = 0;
  auto pipeline = [&](bool with_viz) {
    launch::Launcher launcher(so);
    launch::RunPlan plan;
    if (with_viz) {
      const int port = freeLoopbackPort(SOCK_STREAM);
      const std::vector<std::string> background =
          viz_idle ? std::vector<std::string>{"--idle"} : std::vector<std::string>{"--nice", "10"};
      std::vector<std::string> viz_args = {"--port", std::to_string(port), "--robot", "justin19"};
      std::vector<std::string> rec_args = {"record", "--out", so.log_dir + "/bench_viz.mcap"};
      std::vector<std::string> client_args = {"--port", std::to_string(port)};
      for (auto* v : {&viz_args, &rec_args, &client_args})
        v->insert(v->end(), background.begin(), background.end());
      // With the viewer, the recording is the viewer's (--record: one participant, so the
      // writers send each sample once to both); alone, tauguard record.
      if (part("viz") && part("record"))
        viz_args.insert(viz_args.end(), {"--record", so.log_dir + "/bench_viz.mcap"});
      if (part("viz")) plan.services.push_back(launch::silent(launch::service("viz", viz_args)));
      launch::ProcessSpec recorder = launch::silent(launch::service("record", rec_args));
      recorder.program = node::executableDir() + "/tauguard";
      if (part("record") && !part("viz")) plan.services.push_back(recorder);
      launch::ProcessSpec client = launch::silent(launch::service("viz_client", client_args));
      client.dds = false;
      if (part("viz") && part("client")) plan.services.push_back(client);
    }
    plan.services.push_back(launch::service("collision_server", {"--robot", "justin19"}));
    plan.services.push_back(
        launch::service("controller", {"--robot", setup.urdf_path, "--scene", scene_path,
                                       "--period", launch::joinNumbers({run.period})}));
    // The bridge waits for the joint_state readers of the collision server and the controller
    // (and of the viewer and the recorder).
    plan.driver = launch::service(
        "sim_bridge", {"--robot", setup.urdf_path, "--q0", launch::joinNumbers(scene.q0),
                       "--wait-subscribers",
                       std::to_string(2 + (with_viz && part("viz") ? 1 : 0) +
                                      (with_viz && part("record") && !part("viz") ? 1 : 0)),
                       "--steps",
                       std::to_string(per_block)});
    // Discovery (with security, a participant handshake) must complete within 120 s.
    plan.discovery_timeout = std::chrono::seconds(120);
    plan.max_wall_s = block_s + 120;
    cpus.place(plan);
    const launch::RunOutcome outcome = launch::runSystem(launcher, rec, plan);
    if (!outcome.ok())
      throw std::runtime_error(std::string("the pipeline run failed") + tag + ": " +
                               outcome.describe());
    // From the bridge's exit lines: a short block may end before this process's reader of
    // latency_report matched the new bridge's writer.
    Pipeline p;
    const std::string log = launcher.path("sim_bridge.log");
    try {
      const std::string text = readAll(log);
      const bench::BridgeE2e e = bench::parseBridgeE2e(text);
      p.p50 = e.p50_us, p.p99 = e.p99_us, p.max = e.max_us;
      p.answered = static_cast<long>(e.count), p.over_1ms = static_cast<long>(e.over_1ms);
      p.cycles = static_cast<long>(e.cycles), p.overruns = static_cast<long>(e.overruns);
      if (p.cycles != per_block)
        throw std::invalid_argument("the bridge ran " + std::to_string(p.cycles) +
                                    " cycles, not its " + std::to_string(per_block) + " steps");
      const bench::BridgeWatchdog wd = bench::parseBridgeWatchdog(text);
      p.trips = static_cast<long>(wd.trips), p.safe_cycles = static_cast<long>(wd.safe_cycles);
      p.runs = wd.runs;
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string(e.what()) + " (" + log + ")");
    }
    if (with_viz) {
      viz_frames = recorded = -1;
      if (part("viz") && part("client")) {
        // "viz_client: client ID: N frames": the number after the id.
        const std::string text = readAll(launcher.path("viz_client.log"));
        const std::size_t at = text.rfind(": client ");
        if (at != std::string::npos) {
          const std::size_t colon = text.find(": ", at + 9);
          if (colon != std::string::npos)
            viz_frames = std::strtol(text.c_str() + colon + 2, nullptr, 10);
        }
      }
      if (part("record") && part("viz"))
        recorded = lastNumberAfter(readAll(launcher.path("viz.log")), "viz: recorded ");
      else if (part("record"))
        recorded = lastNumberAfter(readAll(launcher.path("record.log")), "record: ");
    }
    return p;
  };

  std::fprintf(progress,
               "%d blocks%s, each %.0f s of: bare UDP ping-pong, Fast DDS ping-pong, pipeline "
               "(1 kHz, real time)\n",
               n_blocks, tag, block_s);
  std::fflush(progress);
  for (int b = 0; b < n_blocks && !node::stopRequested(); ++b) {
    Block blk;
    blk.udp = pingPong(true);
    blk.dds = pingPong(false);
    if (compare_viz && b % 2 == 1) {  // alternating order: a drift hits both legs alike
      blk.pipe_viz = pipeline(true);
      blk.pipe = pipeline(false);
    } else {
      blk.pipe = pipeline(false);
      if (compare_viz) blk.pipe_viz = pipeline(true);
    }
    blk.viz_frames = viz_frames, blk.recorded_messages = recorded;
    const bench::BlockFigures f = blk.figures();
    std::fprintf(progress,
                 "  block %d: UDP p50 %5.0f us, Fast DDS p50 %5.0f p99 %5.0f, e2e p50 %5.0f p99 "
                 "%5.0f: DDS/UDP %.2f, e2e/DDS p50 %.2f p99 %.2f; trips DDS %lu pipeline %ld\n",
                 b + 1, f.udp_p50, f.dds_p50, f.dds_p99, f.e2e_p50, f.e2e_p99, f.dds_over_udp_p50(),
                 f.e2e_over_dds_p50(), f.e2e_over_dds_p99(),
                 static_cast<unsigned long>(blk.dds.watchdog.trips(run.watchdog_cycles)),
                 blk.pipe.trips);
    if (compare_viz)
      std::fprintf(progress,
                   "           with viewer and recorder: e2e p50 %5.0f p99 %5.0f (%+.1f %%, %+.1f %%); "
                   "client frames %ld, recorded %ld messages\n",
                   blk.pipe_viz.p50, blk.pipe_viz.p99, 100 * (blk.pipe_viz.p50 / blk.pipe.p50 - 1),
                   100 * (blk.pipe_viz.p99 / blk.pipe.p99 - 1), blk.viz_frames,
                   blk.recorded_messages);
    std::fflush(progress);
    run.blocks.push_back(std::move(blk));
  }
  if (run.blocks.empty()) throw std::runtime_error("stopped before the first block ended");

  // Summary: ratios and quantiles as medians over the blocks, counts and runs summed.
  std::vector<bench::BlockFigures> figs;
  std::vector<double> v[9];
  for (const Block& b : run.blocks) {
    figs.push_back(b.figures());
    v[0].push_back(b.udp.p50), v[1].push_back(b.udp.p99), v[2].push_back(b.dds.p50);
    v[3].push_back(b.dds.p99), v[4].push_back(b.pipe.p50), v[5].push_back(b.pipe.p99);
    v[6].push_back(b.udp.max), v[7].push_back(b.dds.max), v[8].push_back(b.pipe.max);
    for (Ping* t : {&run.udp_total, &run.dds_total}) {
      const Ping& s = t == &run.udp_total ? b.udp : b.dds;
      t->cycles += s.cycles, t->count += s.count, t->lost += s.lost;
      t->late_or_lost += s.late_or_lost;
      t->watchdog.merge(s.watchdog), t->late.merge(s.late);
    }
    Pipeline& p = run.pipe_total;
    p.answered += b.pipe.answered, p.over_1ms += b.pipe.over_1ms, p.cycles += b.pipe.cycles;
    p.overruns += b.pipe.overruns, p.trips += b.pipe.trips;
    p.safe_cycles += b.pipe.safe_cycles;
    p.runs.merge(b.pipe.runs);
  }
  if (compare_viz) {
    std::vector<double> p50, p99, r50, r99;
    for (const Block& b : run.blocks) {
      p50.push_back(b.pipe_viz.p50), p99.push_back(b.pipe_viz.p99);
      r50.push_back(b.pipe_viz.p50 / b.pipe.p50), r99.push_back(b.pipe_viz.p99 / b.pipe.p99);
      Pipeline& q = run.pipe_viz_total;
      q.answered += b.pipe_viz.answered, q.over_1ms += b.pipe_viz.over_1ms;
      q.cycles += b.pipe_viz.cycles, q.overruns += b.pipe_viz.overruns;
      q.trips += b.pipe_viz.trips, q.safe_cycles += b.pipe_viz.safe_cycles;
      q.max = std::max(q.max, b.pipe_viz.max);
    }
    run.pipe_viz_total.p50 = bench::median(p50), run.pipe_viz_total.p99 = bench::median(p99);
    run.viz_ratio_p50 = bench::median(r50), run.viz_ratio_p99 = bench::median(r99);
  }
  run.udp_total.p50 = bench::median(v[0]), run.udp_total.p99 = bench::median(v[1]);
  run.dds_total.p50 = bench::median(v[2]), run.dds_total.p99 = bench::median(v[3]);
  run.pipe_total.p50 = bench::median(v[4]), run.pipe_total.p99 = bench::median(v[5]);
  run.udp_total.max = *std::max_element(v[6].begin(), v[6].end());
  run.dds_total.max = *std::max_element(v[7].begin(), v[7].end());
  run.pipe_total.max = *std::max_element(v[8].begin(), v[8].end());
  run.ratio_dds_udp = bench::medianRatio(figs, &bench::BlockFigures::dds_over_udp_p50);
  run.ratio_e2e_p50 = bench::medianRatio(figs, &bench::BlockFigures::e2e_over_dds_p50);
  run.ratio_e2e_p99 = bench::medianRatio(figs, &bench::BlockFigures::e2e_over_dds_p99);
  const Pipeline& p = run.pipe_total;
  run.unanswered_fraction =
      p.cycles ? static_cast<double>(p.cycles - p.answered) / static_cast<double>(p.cycles) : 1.0;
  run.lost_fraction = run.dds_total.cycles ? static_cast<double>(run.dds_total.lost) /
                                                 static_cast<double>(run.dds_total.cycles)
                                           : 1.0;
  const int w = run.watchdog_cycles;
  run.dds_trips_per_min =
      bench::perMinute(run.dds_total.watchdog.trips(w),
                       static_cast<std::uint64_t>(run.dds_total.cycles), run.period);
  run.late_runs_per_min = bench::perMinute(
      run.dds_total.late.trips(w), static_cast<std::uint64_t>(run.dds_total.cycles), run.period);
  run.pipe_trips_per_min = bench::perMinute(static_cast<std::uint64_t>(p.trips),
                                            static_cast<std::uint64_t>(p.cycles), run.period);
  std::error_code ec;
  std::filesystem::remove_all(so.log_dir, ec);
  return run;
}

// The goals of issue 12: (name, value, bound, met).
struct Goal {
  const char* name;
  double value, bound;
  bool met() const { return value <= bound; }
};

std::vector<Goal> goals(const Run& r) {
  std::vector<Goal> g = {{"dds_over_udp_p50", r.ratio_dds_udp, 3.0},
                         {"e2e_over_dds_p50", r.ratio_e2e_p50, 1.15},
                         {"e2e_over_dds_p99", r.ratio_e2e_p99, 1.3},
                         {"unanswered_fraction", r.unanswered_fraction, 2.0 * r.lost_fraction},
                         {"pipeline_trips_per_min", r.pipe_trips_per_min, 1.5 * r.dds_trips_per_min}};
  // Issue 15: with the viewer connected and recording on, the e2e latency changes by <= 5 %.
  if (r.compare_viz) {
    g.push_back({"viz_e2e_p50_change", std::abs(r.viz_ratio_p50 - 1), 0.05});
    g.push_back({"viz_e2e_p99_change", std::abs(r.viz_ratio_p99 - 1), 0.05});
  }
  return g;
}

void writePing(JsonWriter& w, const Ping& p, int wd, double period) {
  w.beginObject().key("p50").value(p.p50).key("p99").value(p.p99).key("max").value(p.max);
  w.key("cycles").value(p.cycles).key("count").value(p.count).key("lost").value(p.lost);
  w.key("late_or_lost").value(p.late_or_lost);
  w.key("watchdog_trips").value(static_cast<long>(p.watchdog.trips(wd)));
  w.key("watchdog_trips_per_min")
      .value(bench::perMinute(p.watchdog.trips(wd), static_cast<std::uint64_t>(p.cycles), period));
  w.key("late_runs").value(static_cast<long>(p.late.trips(wd)));
  w.endObject();
}

void writePipeline(JsonWriter& w, const Pipeline& p, double period) {
  w.beginObject().key("p50").value(p.p50).key("p99").value(p.p99).key("max").value(p.max);
  w.key("count").value(p.answered).key("over_1ms").value(p.over_1ms);
  w.key("cycles").value(p.cycles).key("cycles_without_command").value(p.cycles - p.answered);
  w.key("bridge_overruns").value(p.overruns);
  w.key("watchdog_trips").value(p.trips).key("safe_torque_cycles").value(p.safe_cycles);
  w.key("watchdog_trips_per_min")
      .value(bench::perMinute(static_cast<std::uint64_t>(p.trips),
                              static_cast<std::uint64_t>(p.cycles), period));
  w.endObject();
}

void writeJson(JsonWriter& w, const Run& r) {
  w.beginObject().key("security").value(r.secured).key("watchdog_cycles").value(r.watchdog_cycles);
  w.key("loop_cpu");
  if (r.cpus.active())
    w.value(r.cpus.loop_cpu);
  else
    w.null();
  w.key("blocks").beginArray();
  for (const Block& b : r.blocks) {
    const bench::BlockFigures f = b.figures();
    w.beginObject().key("udp_round_trip_us");
    writePing(w, b.udp, r.watchdog_cycles, r.period);
    w.key("raw_round_trip_us");
    writePing(w, b.dds, r.watchdog_cycles, r.period);
    w.key("e2e_us");
    writePipeline(w, b.pipe, r.period);
    w.key("dds_over_udp_p50").value(f.dds_over_udp_p50());
    w.key("e2e_over_dds_p50").value(f.e2e_over_dds_p50());
    w.key("e2e_over_dds_p99").value(f.e2e_over_dds_p99());
    if (r.compare_viz) {
      w.key("e2e_with_viz_us");
      writePipeline(w, b.pipe_viz, r.period);
      w.key("viz_client_frames").value(b.viz_frames);
      w.key("recorded_messages").value(b.recorded_messages);
    }
    w.endObject();
  }
  w.endArray();
  // The whole run: quantiles are medians over the blocks, counts sums.
  w.key("udp_round_trip_us");
  writePing(w, r.udp_total, r.watchdog_cycles, r.period);
  w.key("raw_round_trip_us");
  writePing(w, r.dds_total, r.watchdog_cycles, r.period);
  w.key("e2e_us");
  writePipeline(w, r.pipe_total, r.period);
  w.key("median_ratios")
      .beginObject()
      .key("dds_over_udp_p50")
      .value(r.ratio_dds_udp)
      .key("e2e_over_dds_p50")
      .value(r.ratio_e2e_p50)
      .key("e2e_over_dds_p99")
      .value(r.ratio_e2e_p99)
      .endObject();
  if (r.compare_viz) {
    w.key("e2e_with_viz_us");
    writePipeline(w, r.pipe_viz_total, r.period);
    w.key("viz_cost")
        .beginObject()
        .key("e2e_p50_ratio")
        .value(r.viz_ratio_p50)
        .key("e2e_p99_ratio")
        .value(r.viz_ratio_p99)
        .endObject();
  }
  w.key("unanswered_fraction").value(r.unanswered_fraction);
  w.key("pingpong_lost_fraction").value(r.lost_fraction);
  // Trips per minute for other watchdog_cycles, from the same runs of missed cycles.
  w.key("watchdog_table").beginArray();
  for (int c = 1; c <= 10; ++c) {
    w.beginObject().key("watchdog_cycles").value(c);
    w.key("pingpong_trips_per_min")
        .value(bench::perMinute(r.dds_total.watchdog.trips(c),
                                static_cast<std::uint64_t>(r.dds_total.cycles), r.period));
    w.key("pipeline_trips_per_min")
        .value(bench::perMinute(r.pipe_total.runs.trips(c),
                                static_cast<std::uint64_t>(r.pipe_total.cycles), r.period));
    w.endObject();
  }
  w.endArray();
  w.key("goals").beginObject();
  for (const Goal& g : goals(r))
    w.key(g.name)
        .beginObject()
        .key("value")
        .value(g.value)
        .key("bound")
        .value(g.bound)
        .key("met")
        .value(g.met())
        .endObject();
  w.endObject().endObject();
}

void printText(const Run& r) {
  if (r.secured) std::printf("-- with DDS Security --\n");
  std::printf("%zu blocks; p50 and p99: medians over the blocks; CPU plan: %s\n", r.blocks.size(),
              r.cpus.describe().c_str());
  const auto ping = [&](const char* name, const Ping& p) {
    std::printf(
        "%-19s p50 %7.1f us  p99 %7.1f us  max %7.1f us  (%ld cycles, %ld lost, %ld late or "
        "lost; watchdog trips %lu = %.2f/min)\n",
        name, p.p50, p.p99, p.max, p.cycles, p.lost, p.late_or_lost,
        static_cast<unsigned long>(p.watchdog.trips(r.watchdog_cycles)),
        bench::perMinute(p.watchdog.trips(r.watchdog_cycles), static_cast<std::uint64_t>(p.cycles),
                         r.period));
  };
  ping("bare UDP round trip", r.udp_total);
  ping("Fast DDS round trip", r.dds_total);
  const Pipeline& p = r.pipe_total;
  std::printf(
      "end-to-end          p50 %7.1f us  p99 %7.1f us  max %7.1f us  (%ld commands in %ld "
      "cycles; watchdog trips %ld = %.2f/min, safe-torque cycles %ld)\n",
      p.p50, p.p99, p.max, p.answered, p.cycles, p.trips, r.pipe_trips_per_min, p.safe_cycles);
  std::printf("bridge overruns %ld\n", p.overruns);
  if (r.compare_viz) {
    const Pipeline& q = r.pipe_viz_total;
    std::printf(
        "with viewer+recorder p50 %7.1f us  p99 %7.1f us  max %7.1f us  (%ld commands in %ld "
        "cycles; watchdog trips %ld)\n",
        q.p50, q.p99, q.max, q.answered, q.cycles, q.trips);
    std::printf("viewer+recorder cost: e2e p50 x %.3f (%+.1f %%), p99 x %.3f (%+.1f %%) (medians of "
                "the per-block ratios)\n",
                r.viz_ratio_p50, 100 * (r.viz_ratio_p50 - 1), r.viz_ratio_p99,
                100 * (r.viz_ratio_p99 - 1));
  }
  std::printf("the ping-pong's runs of %d consecutive late or lost round trips: %lu (%.2f/min)\n",
              r.watchdog_cycles,
              static_cast<unsigned long>(r.dds_total.late.trips(r.watchdog_cycles)),
              r.late_runs_per_min);
  std::printf("per block  DDS/UDP p50  e2e/DDS p50  e2e/DDS p99\n");
  for (std::size_t b = 0; b < r.blocks.size(); ++b) {
    const bench::BlockFigures f = r.blocks[b].figures();
    std::printf("  %2zu      %8.2f     %8.2f     %8.2f\n", b + 1, f.dds_over_udp_p50(),
                f.e2e_over_dds_p50(), f.e2e_over_dds_p99());
  }
  std::printf("  median  %8.2f     %8.2f     %8.2f\n", r.ratio_dds_udp, r.ratio_e2e_p50,
              r.ratio_e2e_p99);
  std::printf("goals:\n");
  for (const Goal& g : goals(r))
    std::printf("  %-24s %10.4f <= %10.4f  %s\n", g.name, g.value, g.bound,
                g.met() ? "met" : "NOT met");
}

}  // namespace

int benchLatencyMain(int argc, char** argv) {
  double duration = 60, block = 5;
  int domain = 150 + static_cast<int>(::getpid() % 50);
  bool json = false, compare = false, compare_viz = false, viz_idle = false;
  std::string viz_parts = "viz,client,record";
  launch::CpuPlan cpus;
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
      else if (a == "--block")
        block = args.number();
      else if (a == "--domain")
        domain = static_cast<int>(args.whole());
      else if (a == "--security" || a == "--compare-security") {
        if (!security.empty())
          throw UsageError("give one of --security and --compare-security, once");
        compare = a == "--compare-security";
        security = args.value();
      } else if (a == "--insecure")
        insecure = true;
      else if (a == "--json")
        json = true;
      else if (a == "--compare-viz")
        compare_viz = true;
      else if (a == "--viz-idle")
        viz_idle = true;
      else if (a == "--viz-parts")
        viz_parts = args.value();
      else if (a == "--loop-cpu")
        cpus = launch::loopCpuPlan(args.whole());
      else
        args.unknown();
    }
    if (compare && insecure) throw UsageError("--compare-security and --insecure contradict");
    if (!(duration > 0) || !(block >= 0.2) || !std::isfinite(duration) || !std::isfinite(block))
      throw UsageError("--duration must be > 0 and --block >= 0.2");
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
    if (compare || security.empty())
      runs.push_back(
          runOnce(duration, block, domain, "", json, compare_viz, viz_idle, viz_parts, cpus));
    if (!security.empty())
      runs.push_back(runOnce(duration, block, domain, security, json, compare_viz, viz_idle,
                             viz_parts, cpus));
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
            .value(runs[1].dds_total.p50 - runs[0].dds_total.p50)
            .key("raw_round_trip_p99")
            .value(runs[1].dds_total.p99 - runs[0].dds_total.p99);
        w.key("e2e_p50")
            .value(runs[1].pipe_total.p50 - runs[0].pipe_total.p50)
            .key("e2e_p99")
            .value(runs[1].pipe_total.p99 - runs[0].pipe_total.p99);
        w.endObject().endObject();
      }
      std::cout << std::endl;
    } else {
      for (const Run& r : runs) printText(r);
      if (compare)
        std::printf(
            "security cost: raw round trip p50 %+.1f us, p99 %+.1f us; end-to-end p50 %+.1f us, "
            "p99 %+.1f us\n",
            runs[1].dds_total.p50 - runs[0].dds_total.p50,
            runs[1].dds_total.p99 - runs[0].dds_total.p99,
            runs[1].pipe_total.p50 - runs[0].pipe_total.p50,
            runs[1].pipe_total.p99 - runs[0].pipe_total.p99);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard bench latency: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli

#include "bench_recording.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "apps/launch/launcher.hpp"
#include "apps/launch/security_setup.hpp"
#include "apps/launch/system_recorder.hpp"
#include "apps/record/mcap_stats.hpp"
#include "apps/record/mcap_writer.hpp"
#include "controller/scene.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/collision/collision_model.hpp"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/common/paths.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/process.hpp"

namespace tauguard::cli {
namespace {

constexpr const char* kUsage =
    "usage: tauguard bench recording [--duration S] [--file FILE.mcap] [--keep FILE.mcap] "
    "[--zstd-level N] [--chunk-size MiB] [--compact] [--trial-mb MB] [--recorder EXE] [--domain N] [--security DIR | "
    "--insecure] [--json]\n";
constexpr const char* kHelp =
    "The size of a recording of every topic (tauguard record) during the soak's real-time run at "
    "1 kHz\n"
    "(sim_bridge, collision_server, controller; config/scenes/soak.yaml), against issue 15's goal: "
    "below\n"
    "50 MB (10^6 bytes) per minute. The run lasts --duration (default 60 s) and the figure is "
    "per minute of\n"
    "the recording (first to last message), so a short run's figure is an extrapolation: the "
    "soak repeats\n"
    "the same motion, its rate does not grow. Then, per topic: messages, CDR bytes and the "
    "topic's records\n"
    "compressed alone (same level and chunk size); and trials of other zstd levels and chunk "
    "sizes on the\n"
    "first --trial-mb of the recording's records: ratio, projected MB per minute, and the CPU "
    "time zstd\n"
    "needs per minute of recording (one core; the recorder compresses on its tap thread).\n"
    "  --duration S      the run (default 60)\n"
    "  --file FILE.mcap  no run: measure this recording\n"
    "  --keep FILE.mcap  keep the run's recording there (default: deleted with the logs)\n"
    "  --zstd-level N    the recorder's level (default: tauguard record's)\n"
    "  --chunk-size MiB  the recorder's chunk size (default: tauguard record's)\n"
    "  --compact         the recorder with --compact (tauguard record --help)\n"
    "  --trial-mb MB     records the trials compress, in 16 MiB windows spread over the file "
    "(default 32)\n"
    "  --recorder EXE    the tauguard executable whose `record` runs (default this one: compare "
    "builds)\n"
    "  --domain N        DDS domain (default 150 + pid % 50)\n"
    "  --json            the figures as one JSON object\n"
    "Exits 0 whether or not the goal is met (the figures say).\n";

constexpr double kGoalMbPerMin = 50;

void printText(const record::RecordingSize& r, int level, std::size_t chunk, bool measured_run) {
  const double min = r.duration_s / 60.0;
  std::printf("recording %s: zstd level %d, chunks %.2f MiB (the trials and per-topic figures; "
              "the file's own are the recorder's)\n", r.path.c_str(), level,
              static_cast<double>(chunk) / (1 << 20));
  std::printf("  %.1f MB in %.1f s of recording (the busiest topic's first to last message; %llu "
              "messages): %.1f MB per minute%s\n",
              static_cast<double>(r.file_bytes) / 1e6, r.duration_s,
              static_cast<unsigned long long>(r.messages), r.megabytesPerMinute(),
              measured_run ? " (extrapolated from this run: the soak's rate is steady)" : "");
  std::printf("  10 minutes: %.0f MB; goal < %.0f MB per minute: %s\n",
              r.megabytesPerMinute() * 10, kGoalMbPerMin,
              r.megabytesPerMinute() < kGoalMbPerMin ? "met" : "NOT met");
  std::printf("  per topic (MB per minute)     msgs/s   CDR   records zstd alone   bytes/msg zstd\n");
  for (const auto& t : r.topics) {
    const double per_min = min > 0 ? 1.0 / min : 0;
    std::printf("    %-24s %9.1f %7.2f %11.2f              %8.1f\n", t.topic.c_str(),
                static_cast<double>(t.messages) / std::max(r.duration_s, 1e-9),
                static_cast<double>(t.message_bytes) / 1e6 * per_min,
                static_cast<double>(t.compressed_bytes) / 1e6 * per_min,
                t.messages ? static_cast<double>(t.compressed_bytes) / static_cast<double>(t.messages) : 0);
  }
  if (!r.trials.empty()) {
    std::printf("  trials on %.0f MB of records: level  chunk MiB   ratio   MB/min (projected)   "
                "zstd CPU s per min of recording\n",
                static_cast<double>(r.trials.front().input_bytes) / 1e6);
    for (const auto& t : r.trials) {
      const double cpu_per_min =
          t.input_bytes ? t.cpu_s * static_cast<double>(r.record_bytes) /
                              static_cast<double>(t.input_bytes) / std::max(min, 1e-9)
                        : 0;
      std::printf("                                 %5d  %9.2f  %6.3f   %10.1f             %8.2f\n",
                  t.level, static_cast<double>(t.chunk_size) / (1 << 20), t.ratio(),
                  r.projectedMegabytesPerMinute(t), cpu_per_min);
    }
  }
}

void writeJson(const record::RecordingSize& r, int level, std::size_t chunk) {
  JsonWriter w(std::cout);
  const double min = std::max(r.duration_s / 60.0, 1e-9);
  w.beginObject().key("file").value(r.path).key("zstd_level").value(level);
  w.key("chunk_size").value(static_cast<long>(chunk));
  w.key("file_bytes").value(static_cast<long>(r.file_bytes)).key("duration_s").value(r.duration_s);
  w.key("messages").value(static_cast<long>(r.messages));
  w.key("mb_per_min").value(r.megabytesPerMinute()).key("goal_mb_per_min").value(kGoalMbPerMin);
  w.key("goal_met").value(r.megabytesPerMinute() < kGoalMbPerMin);
  w.key("topics").beginArray();
  for (const auto& t : r.topics)
    w.beginObject()
        .key("topic")
        .value(t.topic)
        .key("messages")
        .value(static_cast<long>(t.messages))
        .key("cdr_mb_per_min")
        .value(static_cast<double>(t.message_bytes) / 1e6 / min)
        .key("compressed_alone_mb_per_min")
        .value(static_cast<double>(t.compressed_bytes) / 1e6 / min)
        .endObject();
  w.endArray().key("trials").beginArray();
  for (const auto& t : r.trials)
    w.beginObject()
        .key("zstd_level")
        .value(t.level)
        .key("chunk_size")
        .value(static_cast<long>(t.chunk_size))
        .key("ratio")
        .value(t.ratio())
        .key("projected_mb_per_min")
        .value(r.projectedMegabytesPerMinute(t))
        .key("zstd_cpu_s_per_min")
        .value(t.input_bytes ? t.cpu_s * static_cast<double>(r.record_bytes) /
                                   static_cast<double>(t.input_bytes) / min
                             : 0)
        .endObject();
  w.endArray().endObject();
  std::cout << std::endl;
}

}  // namespace

int benchRecordingMain(int argc, char** argv) {
  double duration = 60, trial_mb = 32;
  int domain = 150 + static_cast<int>(::getpid() % 50);
  int level = record::McapWriter::kDefaultZstdLevel;
  std::size_t chunk = record::McapWriter::kDefaultChunkSize;
  std::string file, keep, recorder = node::executableDir() + "/tauguard";
  bool json = false, level_given = false, chunk_given = false, compact = false;
  launch::SecurityChoice security_choice;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n" << kHelp << launch::securityOptionsHelp();
        return 0;
      } else if (a == "--duration") {
        duration = args.number(1);
      } else if (a == "--file") {
        file = args.value();
      } else if (a == "--keep") {
        keep = args.value();
      } else if (a == "--zstd-level") {
        level = static_cast<int>(args.whole());
        level_given = true;
        if (level < 1 || level > 19) throw UsageError("--zstd-level must be in 1-19");
      } else if (a == "--chunk-size") {
        const double mib = args.number(0.0625);
        if (mib > 256) throw UsageError("--chunk-size must be in [0.0625, 256] MiB");
        chunk = static_cast<std::size_t>(mib * (1 << 20));
        chunk_given = true;
      } else if (a == "--trial-mb") {
        trial_mb = args.number(0);
      } else if (a == "--compact") {
        compact = true;
      } else if (a == "--recorder") {
        recorder = std::filesystem::absolute(args.value()).string();
      } else if (a == "--domain") {
        domain = static_cast<int>(args.whole());
      } else if (a == "--json") {
        json = true;
      } else if (!launch::parseSecurityOption(
                     a, [&] { return args.value(); }, security_choice)) {
        args.unknown();
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "tauguard bench recording: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    std::FILE* progress = json ? stderr : stdout;
    const std::vector<int> levels = {1, 3, 6, 9, 15};
    const std::vector<std::size_t> chunks = {1u << 20, 4u << 20, 16u << 20};
    const auto trial_bytes = static_cast<std::uint64_t>(trial_mb * 1e6);
    bool measured_run = false;
    std::string dir;
    if (file.empty()) {
      measured_run = true;
      dir = (std::filesystem::temp_directory_path() /
             ("tauguard-bench-recording-" + std::to_string(::getpid())))
                .string();
      std::filesystem::create_directories(dir);
      file = keep.empty() ? dir + "/soak.mcap" : keep;
      const std::string security =
          launch::resolveSecurity(security_choice, "tauguard bench recording", std::cerr);
      const collision::RobotSetup setup = collision::loadRobot("justin19");
      const std::string scene_path = configDir() + "/scenes/soak.yaml";
      const controller::Scene scene = controller::loadScene(scene_path, setup.model.nv);
      const double period = bridge::loadBridgeConfig(configDir() + "/bridge.yaml").period;
      const dds::DdsOptions o = launch::recorderOptions(domain, security);
      node::RecordedStreams streams;
      streams.joint_state = streams.torque_command = false;
      dds::Recreatable<launch::RecorderParts> reports("the benchmark's reader", [&](int) {
        return std::make_unique<launch::RecorderParts>(
            o, "bench", static_cast<std::uint32_t>(setup.model.nv), streams);
      });
      launch::SystemOptions so;
      so.domain = domain;
      so.log_dir = dir;
      so.security_dir = security;
      launch::Launcher launcher(so);
      launch::RunPlan plan;
      // The recorder's own defaults unless given (an older build's record has no such options).
      std::vector<std::string> rec_args = {"record", "--out", file};
      if (level_given) rec_args.insert(rec_args.end(), {"--zstd-level", std::to_string(level)});
      if (chunk_given)
        rec_args.insert(rec_args.end(),
                        {"--chunk-size", launch::joinNumbers({static_cast<double>(chunk) / (1 << 20)})});
      if (compact) rec_args.push_back("--compact");
      launch::ProcessSpec rec = launch::silent(launch::service("record", rec_args));
      rec.program = recorder;
      plan.services = {
          rec, launch::service("collision_server", {"--robot", "justin19"}),
          launch::service("controller", {"--robot", setup.urdf_path, "--scene", scene_path,
                                         "--period", launch::joinNumbers({period})})};
      // Three joint_state readers: the collision server, the controller and the recorder.
      plan.driver = launch::service(
          "sim_bridge", {"--robot", setup.urdf_path, "--q0", launch::joinNumbers(scene.q0),
                         "--wait-subscribers", "3", "--steps",
                         std::to_string(std::lround(duration / period))});
      plan.discovery_timeout = std::chrono::seconds(120);
      plan.max_wall_s = duration + 180;
      std::fprintf(progress, "bench recording: %.0f s of the soak at 1 kHz, recorded to %s\n",
                   duration, file.c_str());
      std::fflush(progress);
      const launch::RunOutcome outcome = launch::runSystem(launcher, reports, plan);
      if (!outcome.ok())
        throw std::runtime_error("the run failed: " + outcome.describe() + " (logs in " + dir +
                                 ")");
    }
    const record::RecordingSize r =
        record::analyseRecording(file, level, chunk, levels, chunks, trial_bytes);
    if (json)
      writeJson(r, level, chunk);
    else
      printText(r, level, chunk, measured_run);
    if (!dir.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard bench recording: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli

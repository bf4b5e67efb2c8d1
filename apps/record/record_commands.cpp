#include "record_commands.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <iostream>
#include <set>
#include <thread>

#include "apps/record/background.hpp"
#include "apps/record/mcap_reader.hpp"
#include "apps/record/mcap_recorder.hpp"
#include "services/common/cli_args.hpp"
#include "services/node/node_runtime.hpp"

namespace tauguard::record {
namespace {

std::string topicNames() {
  std::string s;
  for (const auto& t : allTopics()) s += (s.empty() ? "" : ", ") + t.topic;
  return s;
}

constexpr const char* kRecordUsage =
    "usage: tauguard record --out FILE.mcap [--topics a,b,...] [--compression zstd|lz4|none] "
    "[--zstd-level N] [--chunk-size MiB] [--max-rate TOPIC=HZ,...] [--compact] [--nice N | --idle] "
    "[--duration S] [DDS options]\n";

constexpr const char* kReplayUsage =
    "usage: tauguard replay FILE.mcap [--fast] [--topics a,b,...] [--wait-subscribers N] "
    "[DDS options]\n";

/// --compact (McapRecorder's kCompactTopic at kCompactRateHz).
const std::string kCompact =
    std::string(kCompactTopic) + "=" + std::to_string(static_cast<int>(kCompactRateHz));

std::map<std::string, double> parseRates(const std::string& text) {
  std::map<std::string, double> out;
  for (const auto& item : splitList(text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw UsageError("--max-rate: '" + item + "' is not TOPIC=HZ");
    const std::string topic = item.substr(0, eq);
    selectTopics({topic});  // names the known topics if it is not one
    char* end = nullptr;
    const double hz = std::strtod(item.c_str() + eq + 1, &end);
    if (end == item.c_str() + eq + 1 || *end != '\0' || !(hz > 0))
      throw UsageError("--max-rate: '" + item + "': HZ must be a number > 0");
    out[topic] = hz;
  }
  return out;
}

}  // namespace

int recordMain(int argc, char** argv) {
  std::string out, compression = "zstd";
  std::vector<TopicInfo> topics = allTopics();
  double duration = -1;
  int zstd_level = McapWriter::kDefaultZstdLevel;
  std::size_t chunk_size = McapWriter::kDefaultChunkSize;
  std::map<std::string, double> max_rate;
  int nice = 0;  // a recording should be complete: a busy machine would starve a niced one
  bool idle = false;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      if (args.isHelp()) {
        std::cout << kRecordUsage
                  << "Records every tauguard topic (or those of --topics) of a running system into "
                     "an MCAP file\n"
                     "until SIGINT/SIGTERM or --duration: chunked, compressed (zstd by "
                     "default), with the\n"
                     "message index and summary so tools seek by time (Foxglove, the mcap CLI, "
                     "@mcap/core). Schemas\n"
                     "are the IDL (omgidl, idl/tauguard_msgs.idl), messages CDR as on the wire; "
                     "log time = receipt\n"
                     "(CLOCK_REALTIME), publish time = the writer's source timestamp. The "
                     "control processes do not\n"
                     "know it exists (best-effort readers with 2 s of history; the 1 kHz streams "
                     "from the observers'\n"
                     "copies, docs/dds.md, so the loop's writers never send to it). Entries "
                     "beyond a message's counts\n"
                     "are zeroed (apps/record/canonical.hpp): writers leave stale values there.\n"
                     "  --zstd-level N    1-19 (default "
                  << McapWriter::kDefaultZstdLevel
                  << "; docs/viz.md has the measured sizes and costs)\n"
                     "  --chunk-size MiB  uncompressed bytes per chunk (default "
                  << (McapWriter::kDefaultChunkSize >> 20)
                  << ")\n"
                     "  --max-rate T=HZ,...  at most HZ samples a second of topic T (a fixed "
                     "schedule on source time;\n"
                     "                    default: every sample of every topic)\n"
                     "  --compact         --max-rate "
                  << kCompact
                  << ": every state and command, the 16 KB\n"
                     "                    contact reports decimated; the soak at 1 kHz then "
                     "stays below 50 MB a minute\n"
                     "  --nice N          run at nice N, below the control processes (default "
                     "0: as started; a\n"
                     "                    niced recorder loses samples when the machine is busy)\n"
                     "  --idle            run as SCHED_IDLE instead: only on CPU time nothing "
                     "else wants\n"
                  << "topics: " << topicNames() << "\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (args.is("--out")) {
        out = args.value();
      } else if (args.is("--topics")) {
        topics = selectTopics(splitList(args.value()));
      } else if (args.is("--compression")) {
        compression = args.value();
        compressionFromName(compression);
      } else if (args.is("--zstd-level")) {
        zstd_level = static_cast<int>(args.whole());
        if (zstd_level < 1 || zstd_level > 19) throw UsageError("--zstd-level must be in 1-19");
      } else if (args.is("--chunk-size")) {
        const double mib = args.number(0);
        if (!(mib >= 0.0625) || mib > 256)
          throw UsageError("--chunk-size must be in [0.0625, 256] MiB");
        chunk_size = static_cast<std::size_t>(mib * 1024 * 1024);
      } else if (args.is("--max-rate")) {
        for (const auto& [t, hz] : parseRates(args.value())) max_rate[t] = hz;
      } else if (args.is("--nice")) {
        nice = static_cast<int>(args.whole());
        if (nice < 0 || nice > 19) throw UsageError("--nice must be in 0-19");
      } else if (args.is("--idle")) {
        idle = true;
      } else if (args.is("--compact")) {
        for (const auto& [t, hz] : parseRates(kCompact)) max_rate[t] = hz;
      } else if (args.is("--duration")) {
        duration = args.number(0);
      } else {
        args.unknown();
      }
    }
    if (out.empty()) throw UsageError("--out FILE.mcap is required");
    if (topics.empty()) throw UsageError("--topics names no topic");
  } catch (const std::exception& e) {
    std::cerr << "tauguard record: " << e.what() << "\n" << kRecordUsage;
    return 2;
  }
  try {
    // Before any thread exists: every thread of the recorder inherits it.
    if (const std::string e = runInBackground(nice, idle); !e.empty())
      std::fprintf(stderr, "record: %s (running at the normal priority)\n", e.c_str());
    node::installStopHandlers();
    // With DDS Security the recorder reads as the monitor (reads everything, publishes nothing).
    if (options.dds.security_identity.empty()) options.dds.security_identity = "monitor";
    dds::Participant participant(options.dds, "record");
    McapRecorder rec(participant, out, compressionFromName(compression), topics, chunk_size,
                     zstd_level, max_rate);
    std::fprintf(stderr, "record: domain %d, %zu topics -> %s (%s)\n", options.dds.domain_id,
                 topics.size(), out.c_str(), compression.c_str());
    const auto start = std::chrono::steady_clock::now();
    // Each topic's writers as they match (stdout, one line a change): what is recorded from
    // when, and what a script waits for before it starts the run.
    std::vector<int> matched(topics.size(), 0);
    while (!node::stopRequested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (std::size_t i = 0; i < topics.size(); ++i)
        if (const int m = rec.matched(topics[i].topic); m != matched[i]) {
          matched[i] = m;
          std::printf("record: %s: %d writer(s) matched\n", topics[i].topic.c_str(), m);
          std::fflush(stdout);
        }
      if (duration >= 0 &&
          std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration))
        break;
    }
    const auto messages = rec.messages();
    for (std::size_t i = 0; i < topics.size(); ++i)
      if (max_rate.count(topics[i].topic))
        std::fprintf(stderr, "record: %s: %llu samples left out by --max-rate %g Hz\n",
                     topics[i].topic.c_str(), static_cast<unsigned long long>(rec.decimated(i)),
                     max_rate[topics[i].topic]);
    rec.close();
    std::fprintf(stderr, "record: %llu messages written to %s\n",
                 static_cast<unsigned long long>(messages), out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard record: " << e.what() << "\n";
    return 1;
  }
}

int replayMain(int argc, char** argv) {
  std::string file;
  bool fast = false;
  std::set<std::string> only;
  long wait_subscribers = 0;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      if (args.isHelp()) {
        std::cout << kReplayUsage
                  << "Republishes a recording made by tauguard record (or tauguard demo's "
                     "run.mcap) on a DDS domain,\n"
                     "with the topics' own QoS, so the monitor and tauguard_viz can be pointed at "
                     "it (the 1 kHz streams\n"
                     "into the observers' partition, where no bridge or controller reads: "
                     "docs/dds.md). Messages go out\n"
                     "in file order at their recorded pace (log times), or back to back with "
                     "--fast.\n"
                     "  --fast                 as fast as possible\n"
                     "  --topics a,b           only these topics\n"
                     "  --wait-subscribers N   first wait (up to 120 s) until N joint_state "
                     "readers match\n"
                  << node::processOptionsHelp();
        return 0;
      } else if (args.is("--fast")) {
        fast = true;
      } else if (args.is("--topics")) {
        for (const auto& t : selectTopics(splitList(args.value()))) only.insert(t.topic);
      } else if (args.is("--wait-subscribers")) {
        wait_subscribers = args.whole();
      } else if (!args.arg().empty() && args.arg()[0] != '-' && file.empty()) {
        file = args.arg();
      } else {
        args.unknown();
      }
    }
    if (file.empty()) throw UsageError("the recording FILE.mcap is required");
  } catch (const std::exception& e) {
    std::cerr << "tauguard replay: " << e.what() << "\n" << kReplayUsage;
    return 2;
  }
  try {
    node::installStopHandlers();
    dds::Participant participant(options.dds, "replay");
    std::map<std::string, std::unique_ptr<TopicWriter>> writers;
    for (const auto& t : allTopics())
      if (only.empty() || only.count(t.topic))
        writers[t.topic] = std::make_unique<TopicWriter>(participant, t);
    if (wait_subscribers > 0) {
      auto it = writers.find("joint_state");
      if (it == writers.end()) throw UsageError("--wait-subscribers needs joint_state replayed");
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
      while (it->second->matched() < wait_subscribers) {
        if (node::stopRequested()) return 0;
        if (std::chrono::steady_clock::now() > deadline) {
          std::cerr << "tauguard replay: " << it->second->matched() << " of " << wait_subscribers
                    << " joint_state readers matched in 120 s\n";
          return 1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    std::uint64_t first_log = 0, count = 0;
    bool started = false;
    auto wall_start = std::chrono::steady_clock::now();
    readMcap(file, [&](const McapMessage& m) {
      if (node::stopRequested()) return false;
      if (m.channel->message_encoding != "cdr") return true;
      const auto it = writers.find(m.channel->topic);
      if (it == writers.end()) return true;
      if (!started) {
        first_log = m.log_time;
        wall_start = std::chrono::steady_clock::now();
        started = true;
      }
      if (!fast && m.log_time > first_log)
        std::this_thread::sleep_until(wall_start +
                                      std::chrono::nanoseconds(m.log_time - first_log));
      it->second->write(m.data, m.size);
      ++count;
      return true;
    });
    std::fprintf(stderr, "replay: %llu messages from %s\n", static_cast<unsigned long long>(count),
                 file.c_str());
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "tauguard replay: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tauguard replay: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::record

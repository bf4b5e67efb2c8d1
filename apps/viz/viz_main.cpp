// tauguard_viz: the live bridge to Foxglove (foxglove.websocket.v1) and the built-in page
// (docs/viz.md). Subscribes to every topic; each is a channel with its IDL (omgidl, cdr),
// forwarded as it arrives; derived channels in Foxglove's schemas (JSON) at a bounded rate.
// The control processes do not know it exists: it only reads, best effort, on its own thread.
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "apps/record/background.hpp"
#include "apps/record/mcap_recorder.hpp"
#include "apps/record/topic_tap.hpp"
#include "apps/viz/foxglove_schemas.hpp"
#include "apps/viz/foxglove_server.hpp"
#include "apps/viz/scene_builder.hpp"
#include "services/collision/collision_model.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/node/identity.hpp"
#include "services/node/node_runtime.hpp"
#include "services/node/obstacle_messages.hpp"

namespace {

using namespace tauguard;
using json = nlohmann::json;
using eprosima::fastrtps::rtps::SerializedPayload_t;

constexpr const char* kUsage =
    "usage: tauguard_viz [--port N] [--bind ADDR] [--robot NAME|URDF|YAML] [--rate HZ] "
    "[--raw-rate HZ] [--max-buffered MB] [--nice N | --idle] [--record FILE.mcap [--compact]] "
    "[--web DIR] [--duration S] [DDS options]\n";

constexpr const char* kStatusSchema = R"json({
  "title": "tauguard.Status",
  "description": "tauguard_viz's summary for plots and alarms (docs/viz.md)",
  "type": "object",
  "properties": {
    "seq": {"type": "integer"},
    "t": {"type": "number", "description": "state stamp [s], bridge clock"},
    "min_distance": {"type": ["number", "null"], "description": "[m], null without pairs"},
    "n_pairs": {"type": "integer"},
    "activations": {"type": "array", "items": {"type": "number"}},
    "r_sec": {"type": "number"},
    "tau": {"type": "array", "items": {"type": "number"}},
    "joints": {"type": "array", "items": {"type": "string"}},
    "q": {"type": "array", "items": {"type": "number"}, "description": "joint positions, joints' order"},
    "latency_us": {"type": "object", "description": "process -> stage -> p99 [us]"},
    "alarms": {"type": "object", "properties": {
      "safe_torque": {"type": "boolean"}, "law_faults": {"type": "integer"},
      "intruder_samples": {"type": "integer"}, "invalid_samples": {"type": "integer"},
      "silent": {"type": "array", "items": {"type": "string"}},
      "without_writer": {"type": "array", "description": "process: stream, a pinned control stream with no legitimate writer while the process answers states", "items": {"type": "string"}}}},
    "viz_clients": {"type": "array", "description": "the viewer's clients (id: serverInfo metadata client_id), per channel: frames sent, decimated by the rate cap, dropped for a full send buffer", "items": {"type": "object"}}
  }
})json";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Deserializes CDR bytes into an IDL type.
template <typename T, typename PubSub>
bool decode(const std::uint8_t* cdr, std::size_t size, T& out) {
  static thread_local PubSub type;
  static thread_local SerializedPayload_t payload(1 << 16);
  if (payload.max_size < size) payload.reserve(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, cdr, size);
  payload.length = static_cast<std::uint32_t>(size);
  payload.pos = 0;
  return type.deserialize(&payload, &out);
}

std::string cstr(const char* p, std::size_t n) {
  return std::string(p, strnlen(p, n));
}

}  // namespace

int main(int argc, char** argv) {
  viz::ServerOptions so;
  so.web_root =
      std::getenv("TAUGUARD_WEB_DIR") ? std::getenv("TAUGUARD_WEB_DIR") : TAUGUARD_WEB_DIR_DEFAULT;
  std::string robot = "justin19", log_level;
  double rate = 30, raw_rate = 100, duration = -1;
  int nice = 10;
  bool idle = false, compact = false;
  std::string record_path;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      if (args.isHelp()) {
        std::cout
            << kUsage
            << "The live view of a running tauguard system: a Foxglove WebSocket server "
               "(foxglove.websocket.v1)\n"
               "and, on the same port over HTTP, the built-in page (http://ADDR:PORT/).\n"
               "Channels: every DDS topic (encoding cdr, its IDL as the omgidl schema) as it "
               "arrives; derived,\n"
               "JSON in Foxglove's schemas, at most --rate per client: /tf "
               "(foxglove.FrameTransforms, every link),\n"
               "/scene (foxglove.SceneUpdate: collision volumes, contact-point pairs coloured by "
               "activation),\n"
               "/tauguard/status (plots, alarms, the viewer's clients). The URDF is served at "
               "/robot.urdf.\n"
               "Every channel has a rate cap per client (the DDS topics --raw-rate, the derived "
               "ones --rate): the\n"
               "samples between a client's slots are decimated for it. A client whose send buffer "
               "holds more than\n"
               "--max-buffered gets nothing until it drains (frames dropped), so a slow viewer "
               "never slows anything\n"
               "else. Each client's counts per channel (sent, decimated, dropped) are logged when "
               "it leaves.\n"
               "  --port N        TCP port (default 8765; 0: any free port, printed)\n"
               "  --bind ADDR     listen address (default 127.0.0.1; 0.0.0.0 serves other "
               "hosts)\n"
               "  --robot R       the robot (as collision_server --robot; default justin19); "
               "its identity is\n"
               "                  checked against the bridge's robot_description\n"
               "  --rate HZ       derived channels per client (default 30)\n"
               "  --raw-rate HZ   DDS topics per channel and client (default 100: what a browser "
               "or Foxglove\n"
               "                  follows of the 1 kHz streams; 0: every sample)\n"
               "  --max-buffered MB  a client's send-buffer bound (default 4)\n"
               "  --nice N        run at nice N, below the control processes (default 10; 0: as "
               "started)\n"
               "  --idle          run as SCHED_IDLE instead: only on CPU time nothing else "
               "wants\n"
               "  --record FILE   also record every topic into FILE.mcap (as tauguard record, "
               "defaults), on\n"
               "                  the viewer's participant: the writers then send each sample "
               "once to both\n"
               "  --compact       with --record: as tauguard record --compact\n"
               "  --web DIR       the page's folder (default the source tree's web/, "
               "TAUGUARD_WEB_DIR)\n"
               "  --duration S    stop after S seconds (default: on SIGINT/SIGTERM)\n"
               "  --log-level L   trace, debug, info, warn, error\n"
            << node::processOptionsHelp();
        return 0;
      } else if (args.is("--port")) {
        so.port = static_cast<int>(args.whole());
        if (so.port > 65535) throw UsageError("--port must be <= 65535");
      } else if (args.is("--bind")) {
        so.bind = args.value();
      } else if (args.is("--robot")) {
        robot = args.value();
      } else if (args.is("--rate")) {
        rate = args.number(0);
        if (!(rate > 0)) throw UsageError("--rate must be > 0");
      } else if (args.is("--raw-rate")) {
        raw_rate = args.number(0);
        if (!(raw_rate >= 0) || !std::isfinite(raw_rate))
          throw UsageError("--raw-rate must be >= 0 (0: every sample)");
      } else if (args.is("--max-buffered")) {
        const double mb = args.number(0);
        if (!(mb > 0) || mb > 4096) throw UsageError("--max-buffered must be in (0, 4096] MB");
        so.max_buffered_bytes = static_cast<std::size_t>(mb * 1024 * 1024);
      } else if (args.is("--nice")) {
        nice = static_cast<int>(args.whole());
        if (nice < 0 || nice > 19) throw UsageError("--nice must be in 0-19");
      } else if (args.is("--idle")) {
        idle = true;
      } else if (args.is("--record")) {
        record_path = args.value();
      } else if (args.is("--compact")) {
        compact = true;
      } else if (args.is("--web")) {
        so.web_root = args.value();
      } else if (args.is("--duration")) {
        duration = args.number(0);
      } else if (args.is("--log-level")) {
        log_level = args.value();
      } else {
        args.unknown();
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "tauguard_viz: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    // Before any thread exists: every thread of the viewer inherits it (apps/record/background.hpp).
    const std::string nice_error = record::runInBackground(nice, idle);
    node::setupLogging("viz", log_level);
    if (!nice_error.empty()) spdlog::warn("viz: {} (running at the normal priority)", nice_error);
    node::installStopHandlers();
    if (so.bind != "127.0.0.1" && so.bind != "localhost" && so.bind != "::1")
      spdlog::warn("viz: serving {} (not loopback): anyone who reaches it sees the robot's state",
                   so.bind);
    const collision::RobotSetup setup = collision::loadRobot(robot);
    const model::Model& m = setup.model;
    const node::RobotIdentity identity = node::robotIdentity(m);
    viz::SceneBuilder scene(m, setup.collision);

    viz::FoxgloveServer server(so);
    const auto& topics = record::allTopics();
    std::vector<std::uint32_t> topic_channel;
    for (const auto& t : topics)
      topic_channel.push_back(
          server.addChannel({t.topic, "cdr", t.type, record::idlText(), "omgidl", raw_rate}));
    const std::uint32_t ch_tf =
        server.addChannel({"/tf", "json", "foxglove.FrameTransforms", viz::kFrameTransformsSchema,
                           "jsonschema", rate});
    const std::uint32_t ch_scene = server.addChannel(
        {"/scene", "json", "foxglove.SceneUpdate", viz::kSceneUpdateSchema, "jsonschema", rate});
    const std::uint32_t ch_status = server.addChannel(
        {"/tauguard/status", "json", "tauguard.Status", kStatusSchema, "jsonschema", rate});
    server.addFile("/robot.urdf", readFile(setup.urdf_path), "application/xml");
    server.start();
    spdlog::info("viz: robot {} ({} DOF), ws://{}:{} and http://{}:{}/ (domain {})", m.name, m.nv,
                 so.bind, server.port(), so.bind, server.port(), options.dds.domain_id);
    spdlog::info("viz: rate caps per client: DDS topics {}, derived channels {} Hz; send-buffer "
                 "bound {:.1f} MB",
                 raw_rate > 0 ? fmt::format("{} Hz", raw_rate) : std::string("none"), rate,
                 static_cast<double>(so.max_buffered_bytes) / (1024.0 * 1024.0));
    // The port on standard output (tests and scripts read it).
    std::printf("viz: listening on port %d\n", server.port());
    std::fflush(stdout);

    // The derived channels' inputs, newest first; computed at most `rate` times a second.
    std::mutex mutex;
    msg::JointState state;
    msg::ContactPairs pairs;
    msg::ControllerStatus status;
    msg::TorqueCommand command;
    bool have_pairs = false, have_status = false, have_command = false;
    // The newest CDR of the streams the derived channels read, decoded only when they are
    // computed (at most --rate a second), not for each of the 1 kHz samples.
    struct Newest {
      std::vector<std::uint8_t> cdr = std::vector<std::uint8_t>(1 << 16);
      std::size_t size = 0;
      bool fresh = false;
      void keep(const std::uint8_t* p, std::size_t n) {
        if (n > cdr.size()) cdr.resize(n);
        std::memcpy(cdr.data(), p, n);
        size = n;
        fresh = true;
      }
    } newest_pairs, newest_status, newest_command;
    std::uint64_t undecodable = 0;
    auto decodeNewest = [&] {
      if (newest_pairs.fresh) {
        newest_pairs.fresh = false;
        have_pairs = decode<msg::ContactPairs, msg::ContactPairsPubSubType>(
            newest_pairs.cdr.data(), newest_pairs.size, pairs);
        if (!have_pairs) ++undecodable;
      }
      if (newest_status.fresh) {
        newest_status.fresh = false;
        have_status = decode<msg::ControllerStatus, msg::ControllerStatusPubSubType>(
            newest_status.cdr.data(), newest_status.size, status);
        if (!have_status) ++undecodable;
      }
      if (newest_command.fresh) {
        newest_command.fresh = false;
        have_command = decode<msg::TorqueCommand, msg::TorqueCommandPubSubType>(
            newest_command.cdr.data(), newest_command.size, command);
        if (!have_command) ++undecodable;
      }
    };
    std::map<std::string, std::pair<msg::LatencyReport, std::chrono::steady_clock::time_point>>
        reports;
    // The newest obstacle set of each source, with its receipt time: drawn while younger than its
    // lifetime (the receiver's clock, as the collision server holds them: docs/obstacles.md).
    struct HeldSet {
      collision::ObstacleSet set;
      std::chrono::steady_clock::time_point received;
    };
    std::map<std::string, HeldSet> obstacle_sets;
    std::vector<collision::Obstacle> obstacles;
    obstacles.reserve(static_cast<std::size_t>(collision::kMaxObstacles) *
                      collision::kMaxObstacleSources);
    std::string mismatch;
    std::uint64_t last_derived_ns = 0;
    const auto min_gap = static_cast<std::uint64_t>(1e9 / rate);
    Eigen::VectorXd q(m.nv);
    std::vector<viz::PairLine> lines;

    auto derive = [&](std::uint64_t now_ns) {
      decodeNewest();
      for (int k = 0; k < m.nv; ++k) q[k] = state.q()[static_cast<std::size_t>(k)];
      if (server.subscribed(ch_tf)) server.publish(ch_tf, now_ns, scene.frameTransforms(q, now_ns));
      const bool pairs_of_state = have_pairs;
      if (server.subscribed(ch_scene)) {
        lines.clear();
        // A line per reported pair, coloured by the controller's activation of the pair it uses
        // for it: the status entry of the same links (an environment pair's link_b is -1 in
        // both) whose distance is nearest (a link pair may have several volume pairs).
        auto addLine = [&](const msg::ContactPair& cp) {
          viz::PairLine l{};
          for (int k = 0; k < 3; ++k) {
            l.a[k] = cp.point_a()[static_cast<std::size_t>(k)];
            l.b[k] = cp.point_b()[static_cast<std::size_t>(k)];
          }
          l.distance = cp.distance();
          l.activation = -1;
          double nearest = 1e300;
          if (have_status)
            for (std::uint32_t i = 0; i < std::min<std::uint32_t>(status.n_pairs(), 64); ++i)
              if (status.link_a()[i] == cp.link_a() && status.link_b()[i] == cp.link_b() &&
                  std::abs(status.distance()[i] - cp.distance()) < nearest) {
                nearest = std::abs(status.distance()[i] - cp.distance());
                l.activation = status.activation()[i];
              }
          lines.push_back(l);
        };
        if (pairs_of_state) {
          for (std::uint32_t p = 0; p < std::min<std::uint32_t>(pairs.n(), msg::MAX_PAIRS); ++p)
            addLine(pairs.pairs()[p]);
          // The environment pairs (robot - obstacle) after the self pairs.
          for (std::uint32_t p = 0;
               p < std::min<std::uint32_t>(pairs.n_environment(), msg::MAX_ENVIRONMENT_PAIRS); ++p)
            addLine(pairs.environment()[p].pair());
        }
        obstacles.clear();
        const auto now = std::chrono::steady_clock::now();
        for (const auto& [name, held] : obstacle_sets)
          if (now - held.received <= std::chrono::duration<double>(held.set.lifetime_s))
            for (int k = 0; k < held.set.n; ++k)
              obstacles.push_back(held.set.obstacles[static_cast<std::size_t>(k)]);
        // Which contact_pairs sample the lines are (bridge session / state seq).
        const std::string source =
            pairs_of_state ? std::to_string(pairs.header().bridge_id()) + "/" +
                                 std::to_string(pairs.header().seq())
                           : std::string();
        server.publish(ch_scene, now_ns, scene.sceneUpdate(q, lines, now_ns, source, obstacles));
      }
      if (server.subscribed(ch_status)) {
        json s;
        s["seq"] = state.header().seq();
        s["t"] = static_cast<double>(state.header().stamp_ns()) * 1e-9;
        double dmin = 1e300;
        if (have_pairs)
          for (std::uint32_t p = 0; p < std::min<std::uint32_t>(pairs.n(), 64); ++p)
            dmin = std::min(dmin, pairs.pairs()[p].distance());
        s["min_distance"] = dmin < 1e299 ? json(dmin) : json(nullptr);
        s["n_pairs"] = have_pairs ? pairs.n() : 0u;
        json act = json::array();
        if (have_status)
          for (std::uint32_t i = 0; i < std::min<std::uint32_t>(status.n_pairs(), 64); ++i)
            act.push_back(status.activation()[i]);
        s["activations"] = act;
        s["r_sec"] = have_status ? status.r_sec() : 0.0;
        json tau = json::array();
        if (have_command)
          for (std::uint32_t k = 0; k < std::min<std::uint32_t>(command.n(), 64); ++k)
            tau.push_back(command.tau()[k]);
        s["tau"] = tau;
        s["joints"] = m.jointNames();
        json qs = json::array();
        for (int k = 0; k < m.nv; ++k) qs.push_back(q[k]);
        s["q"] = qs;
        json lat = json::object();
        std::uint64_t foreign = 0, invalid = 0;
        json silent = json::array(), without_writer = json::array();
        const auto now = std::chrono::steady_clock::now();
        for (const auto& [proc, r] : reports) {
          json stages = json::object();
          for (std::uint32_t i = 0; i < std::min<std::uint32_t>(r.first.n_stages(), 8); ++i)
            stages[cstr(r.first.stages()[i].name().data(), 24)] = r.first.stages()[i].p99_us();
          lat[proc] = stages;
          foreign += r.first.samples_foreign();
          invalid += r.first.samples_invalid();
          // latency_report is 1 Hz: three missed make a process silent.
          if (now - r.second > std::chrono::seconds(3)) silent.push_back(proc);
          if (r.first.stream_without_writer()[0] != '\0')
            without_writer.push_back(proc + ": " +
                                     cstr(r.first.stream_without_writer().data(), 24));
        }
        s["latency_us"] = lat;
        s["alarms"] = {{"safe_torque", state.bridge_mode() != 0},
                       {"law_faults", have_command ? command.law_faults() : 0},
                       {"intruder_samples", foreign},
                       {"invalid_samples", invalid},
                       {"silent", silent},
                       {"without_writer", without_writer},
                       {"mismatch", mismatch}};
        json vc = json::array();
        for (const auto& c : server.clientStats()) {
          json per = json::object();
          for (const auto& sub : c.subscriptions)
            per[sub.topic] = {{"sent", sub.sent}, {"decimated", sub.decimated},
                              {"dropped", sub.dropped}};
          vc.push_back({{"id", c.id}, {"connected_s", c.connected_s}, {"buffered", c.buffered},
                        {"channels", per}});
        }
        s["viz_clients"] = vc;
        server.publish(ch_status, now_ns, s.dump());
      }
    };

    // With DDS Security the viewer reads as the monitor (reads everything, publishes nothing).
    if (options.dds.security_identity.empty()) options.dds.security_identity = "monitor";
    tauguard::dds::Participant participant(options.dds, "viz");
    // The recording on the same participant: its readers share the viewer's locators, so a
    // writer sends one datagram to both (apps/record/mcap_recorder.hpp).
    std::unique_ptr<record::McapRecorder> recorder;
    if (!record_path.empty()) {
      std::map<std::string, double> rates;
      if (compact) rates[record::kCompactTopic] = record::kCompactRateHz;
      recorder = std::make_unique<record::McapRecorder>(
          participant, record_path, record::Compression::kZstd, record::allTopics(),
          record::McapWriter::kDefaultChunkSize, record::McapWriter::kDefaultZstdLevel, rates);
      spdlog::info("viz: recording every topic into {}{}", record_path, compact ? " (compact)" : "");
    }
    std::size_t i_state = 0, i_pairs = 0, i_status = 0, i_command = 0, i_report = 0, i_robot = 0,
                i_obstacles = topics.size();
    for (std::size_t i = 0; i < topics.size(); ++i) {
      if (topics[i].topic == "joint_state") i_state = i;
      if (topics[i].topic == "contact_pairs") i_pairs = i;
      if (topics[i].topic == "controller_status") i_status = i;
      if (topics[i].topic == "torque_command") i_command = i;
      if (topics[i].topic == "latency_report") i_report = i;
      if (topics[i].topic == "robot_description") i_robot = i;
      if (topics[i].topic == "obstacles") i_obstacles = i;
    }
    // On the tap's thread: forward every sample; keep what the derived channels need.
    record::TopicTap tap(
        participant, topics,
        [&](std::size_t i, std::uint64_t log_ns, std::uint64_t publish_ns, const std::uint8_t* cdr,
            std::size_t size) {
          // The rate cap on the writer's source time: a backlog the tap works off after a stall
          // is thinned as the stream was, not to a few samples of its catch-up burst.
          server.publish(topic_channel[i], log_ns, cdr, size, publish_ns);
          std::lock_guard<std::mutex> lock(mutex);
          bool ok = true;
          if (i == i_pairs) {
            newest_pairs.keep(cdr, size);
          } else if (i == i_status) {
            newest_status.keep(cdr, size);
          } else if (i == i_command) {
            newest_command.keep(cdr, size);
          } else if (i == i_report) {
            msg::LatencyReport r;
            ok = decode<msg::LatencyReport, msg::LatencyReportPubSubType>(cdr, size, r);
            if (ok) reports[cstr(r.process().data(), 32)] = {r, std::chrono::steady_clock::now()};
          } else if (i == i_obstacles) {
            msg::ObstacleSet set_msg;
            ok = decode<msg::ObstacleSet, msg::ObstacleSetPubSubType>(cdr, size, set_msg);
            if (ok) {
              HeldSet held;
              node::obstacleSetFromMsg(set_msg, held.set);
              ok = held.set.check() == collision::ObstacleFault::kNone;
              if (ok) {
                held.received = std::chrono::steady_clock::now();
                obstacle_sets[cstr(set_msg.source().data(), 32)] = held;
              }
            }
          } else if (i == i_robot) {
            msg::RobotDescription d;
            ok = decode<msg::RobotDescription, msg::RobotDescriptionPubSubType>(cdr, size, d);
            if (ok && d.robot_id() != identity.id) {
              mismatch = "the bridge's robot '" + d.name() + "' is not --robot's '" + m.name +
                         "': no derived channels";
              spdlog::error("viz: {}", mismatch);
            } else if (ok) {
              mismatch.clear();
            }
          } else if (i == i_state) {
            // Only states of this robot's size drive the derived channels.
            if (!decode<msg::JointState, msg::JointStatePubSubType>(cdr, size, state) ||
                state.n() != static_cast<std::uint32_t>(m.nv)) {
              ++undecodable;
              return;
            }
            if (!mismatch.empty() || log_ns - last_derived_ns < min_gap) return;
            last_derived_ns = log_ns;
            derive(log_ns);
          }
          if (!ok) ++undecodable;
        });
    const auto start = std::chrono::steady_clock::now();
    auto last_log = start;
    while (!node::stopRequested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const auto now = std::chrono::steady_clock::now();
      if (duration >= 0 && now - start >= std::chrono::duration<double>(duration)) break;
      if (now - last_log >= std::chrono::seconds(10)) {
        last_log = now;
        const auto st = server.stats();
        spdlog::info("viz: {} samples, {} frames sent, {} decimated (rate caps), {} dropped (full "
                     "send buffers)",
                     tap.samples(), st.sent, st.dropped_rate, st.dropped_backpressure);
        for (const auto& c : server.clientStats()) {
          std::uint64_t sent = 0, decimated = 0, dropped = 0;
          for (const auto& sub : c.subscriptions)
            sent += sub.sent, decimated += sub.decimated, dropped += sub.dropped;
          spdlog::info("viz:   client {} ({:.0f} s, {} B buffered): {} sent, {} decimated, {} "
                       "dropped",
                       c.id, c.connected_s, c.buffered, sent, decimated, dropped);
        }
      }
    }
    if (recorder) {
      const auto n = recorder->messages();
      recorder->close();
      spdlog::info("viz: recorded {} messages into {}", n, record_path);
    }
    const auto st = server.stats();
    spdlog::info(
        "viz: stopped: {} samples, {} clients served, {} frames sent, {} decimated (rate caps), {} "
        "dropped (full send buffers), {} samples not decodable",
        tap.samples(), st.clients, st.sent, st.dropped_rate, st.dropped_backpressure, undecodable);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard_viz: " << e.what() << "\n";
    return 1;
  }
}

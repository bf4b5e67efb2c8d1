// The services on separate hosts, emulated with Linux network namespaces (netns_lab.hpp): each
// process in its own namespace behind its own veth link, one Linux bridge between them, UDP
// only (participant profile tauguard_network: no shared memory; every namespace has its own
// interfaces, so Fast DDS sees separate hosts and uses no data sharing either).
//
//  - lockstep, no loss: the torques equal the in-process libraries' (1e-12), as in one namespace;
//  - lockstep, 5 % loss into every process's namespace once the system runs: the same (the
//    bridge offers a state again until it is answered);
//  - real time, Experiment #2 with 5 % loss, then a forced outage of the bridge's link: the
//    hands never touch, the monitor reports the loss and the latency, isolated drops never
//    engage the watchdog, the outage does (safe torque, reported) and the bridge recovers.
//
// The recorder (the test's instrument) is a participant of this process created on a thread
// that entered a namespace of its own; no loss is applied to it, and its socket buffers are
// deep (profile tauguard_network_recorder), so that what it compares is what the processes sent.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>

#include "services/collision/collision_model.hpp"
#include "collision_server/distance_query.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "netns_lab.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/node/node_runtime.hpp"
#include "apps/launch/system_recorder.hpp"
#include "system/library_check.hpp"
#include "system/system_harness.hpp"

namespace tauguard::test {
namespace {

constexpr const char* kProfile = "tauguard_network";
constexpr const char* kRecorderProfile =
    "tauguard_network_recorder";  // the same, deep socket buffers
constexpr int kObserverPriority = 10;
constexpr int kSteps = 300;
const std::string kReachScene =
    std::string(TAUGUARD_SOURCE_DIR) + "/tests/apps/system/data/reach.yaml";
const std::vector<std::string> kHosts = {"sim_bridge", "collision_server", "controller", "monitor",
                                         "recorder"};
const std::vector<std::string> kSystemHosts = {"sim_bridge", "collision_server", "controller",
                                               "monitor"};

/// The namespaces, the processes (each started in its own), and the recorder in its own; in
/// this order, so the recorder goes first and the namespaces last.
struct Hosts {
  Hosts(const std::string& tag, int domain, node::RecordedStreams streams)
      : net(tag, kHosts, domain), sys(domain) {
    for (const auto& h : kSystemHosts) sys.prefix(h, net.exec(h));
    // The observers run under SCHED_FIFO below the control processes (which the real-time test
    // runs at priority 20): time-shared on a loaded 2-core machine they fall behind 3 streams
    // at 1 kHz and lose samples from full socket buffers.
    if (const std::string chrt = toolPath("chrt"); !chrt.empty()) {
      auto words = net.exec("monitor");
      words.insert(words.end(), {chrt, "-f", std::to_string(kObserverPriority)});
      sys.prefix("monitor", words);
    }
    net.inNamespace(
        "recorder",
        [&] {
          dds::DdsOptions o;
          o.domain_id = domain;
          o.profiles_file = source("config/dds_profiles.xml");
          o.participant_profile = kRecorderProfile;
          participant = std::make_unique<dds::Participant>(o, "test_recorder");
          // Its thread and Fast DDS's inherit the namespace and SCHED_FIFO.
          rec = std::make_unique<node::SystemRecorder>(*participant, 19, streams);
        },
        kObserverPriority);
  }
  void setLoss(int percent) {
    for (const auto& h : kSystemHosts) net.setLoss(h, percent);
  }
  std::size_t start(const std::string& name, std::vector<std::string> args) {
    args.insert(args.end(), {"--participant-profile", kProfile});
    return sys.start(name, std::move(args));
  }
  /// Datagrams lost to full socket buffers (a process that did not read in time), per host.
  std::string receiveBufferErrors() {
    std::string out;
    for (const auto& host : kHosts)
      out +=
          (out.empty() ? "" : ", ") + host + " " + std::to_string(net.udpReceiveBufferErrors(host));
    return out;
  }
  NetnsLab net;
  System sys;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<node::SystemRecorder> rec;  // destroyed first, then its participant
};

/// What the lockstep tests compare: states, pairs, commands (and the reports).
node::RecordedStreams lockstepStreams() {
  node::RecordedStreams s;
  s.contact_pairs = true;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Lockstep: the checks of tests/apps/system/test_pipeline.cpp (LockstepTorquesEqualTheLibraries).

/// Discovery in both directions before the first state, as far as it can be seen, so that the
/// recorder records the run from its start: its readers matched the pairs' and the commands'
/// writers, and the collision server matched its readers (its latency reports, published once
/// a second from its start, arrive: SEDP announces the recorder's readers reliably and in
/// order, the latency_report reader last). The controller reports only once states flow.
void waitForDiscovery(Hosts& h) {
  ASSERT_TRUE(h.rec->waitForWriters(std::chrono::seconds(60)))
      << "the recorder did not discover the collision server and controller";
  ASSERT_TRUE(h.rec->waitForReport(
      "collision_server", [](const msg::LatencyReport&) { return true; }, std::chrono::seconds(60)))
      << "the collision server did not discover the recorder";
}

/// Loss from the first command on (the system running), not during discovery: a lost
/// discovery datagram is repaired at the next heartbeat only, and one side of a pair of
/// endpoints can then match seconds after the other, which the test could not wait for.
void lossOnceRunning(Hosts& h, int percent) {
  ASSERT_TRUE(
      h.rec->waitForCommands([](const auto& c) { return !c.empty(); }, std::chrono::seconds(60)))
      << "the controller never answered";
  h.setLoss(percent);
}

void runLockstep(Hosts& h, int loss_percent) {
  h.start("collision_server", {"--robot", "justin19"});
  h.start("controller", {"--robot", source("config/robots/justin19.urdf"), "--scene", kReachScene,
                         "--lockstep", "--status-every", "50"});
  ASSERT_NO_FATAL_FAILURE(waitForDiscovery(h));
  const auto bridge = h.start(
      "sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(),
                     "--lockstep", "--steps", std::to_string(kSteps), "--wait-subscribers", "3"});
  if (loss_percent > 0) {
    ASSERT_NO_FATAL_FAILURE(lossOnceRunning(h, loss_percent));
    std::printf("%d %% loss from state %lu on\n", loss_percent,
                static_cast<unsigned long>(h.rec->newestState()));
  }
  ASSERT_TRUE(h.sys.waitExit(bridge, std::chrono::seconds(240)))
      << "the lockstep run did not finish";
  EXPECT_EQ(h.sys.child(bridge).exit_code, 0);
  expectEveryStateAnswered(*h.rec, kSteps);
  // The recorder may start late: a side can match its peer a little after the other did.
  expectPipelineMatchesLibraries(*h.rec, kSteps, kReachScene, "across namespaces", 2.0 / 3.0);
}

// ---------------------------------------------------------------------------------------------
// Real time.

/// At a configuration: the distance between the volumes of two links (as tauguard demo's
/// LinkDistance) and the smallest distance the collision query reports between any volumes.
class Distances {
 public:
  Distances(const collision::RobotSetup& setup, const std::string& a, const std::string& b)
      : setup_(setup), data_(setup.model, setup.collision) {
    const int la = setup.model.linkIndex(a), lb = setup.model.linkIndex(b);
    auto linkOf = [&](int v) { return setup.collision.volumes[static_cast<std::size_t>(v)].link; };
    for (const auto& p : setup.collision.pairs)
      if ((linkOf(p.a) == la && linkOf(p.b) == lb) || (linkOf(p.a) == lb && linkOf(p.b) == la))
        pairs_.push_back(p);
  }
  bool valid() const { return !pairs_.empty(); }
  /// {between the two links, between any two volumes (infinity if none is within the reporting
  /// distance)}.
  std::pair<double, double> operator()(const Eigen::VectorXd& q) {
    const collision::DistanceReport& r =
        collision::computeDistances(setup_.model, setup_.collision, data_, q);
    double links = std::numeric_limits<double>::infinity(), any = links;
    for (int i = 0; i < r.num_pairs; ++i)
      any = std::min(any, r.pairs[static_cast<std::size_t>(i)].distance);
    for (const auto& p : pairs_)
      links = std::min(links, collision::pairDistance(setup_.collision, data_, p).distance);
    return {links, any};
  }

 private:
  const collision::RobotSetup& setup_;
  collision::CollisionData data_;
  std::vector<collision::VolumePair> pairs_;
};

/// What the monitor's --json lines showed over the run.
struct MonitorSeen {
  int lines = 0, lines_with_e2e = 0;
  long max_lost = 0, max_gaps = 0;
  std::string lost_by;
  std::vector<double> e2e_p50, e2e_p99;
};

MonitorSeen readMonitor(const std::string& log) {
  MonitorSeen m;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '{') continue;
    YAML::Node j;
    try {
      j = YAML::Load(line);
    } catch (const std::exception&) {
      continue;
    }
    ++m.lines;
    for (const char* topic : {"joint_state", "torque_command", "contact_pairs"})
      m.max_gaps = std::max(m.max_gaps, j["gaps"][topic].as<long>());
    for (const auto& p : j["processes"]) {
      const long lost = p["samples_lost"].as<long>();
      if (lost > m.max_lost) {
        m.max_lost = lost;
        m.lost_by = p["process"].as<std::string>();
      }
      if (p["process"].as<std::string>() != "sim_bridge") continue;
      for (const auto& st : p["stages"])
        if (st["name"].as<std::string>() == "e2e" && st["count"].as<long>() > 0) {
          ++m.lines_with_e2e;
          m.e2e_p50.push_back(st["p50_us"].as<double>());
          m.e2e_p99.push_back(st["p99_us"].as<double>());
        }
    }
  }
  return m;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The first recorded state stamped at or after \p t (the last one if none).
std::uint64_t stateAt(const std::map<std::uint64_t, msg::JointState>& states, std::int64_t t) {
  for (const auto& [seq, s] : states)
    if (s.header().stamp_ns() >= t) return seq;
  return states.empty() ? 0 : states.rbegin()->first;
}

/// The bridge's mode changes from its log ("state N: ramping", "state N: running", "state N:
/// no valid command for W cycles: safe torque"), in order: (N, "ramping" | "running" | "safe").
std::vector<std::pair<std::uint64_t, std::string>> bridgeModeChanges(const std::string& log) {
  std::vector<std::pair<std::uint64_t, std::string>> out;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find("] state ");
    if (at == std::string::npos) continue;
    char* end = nullptr;
    const std::uint64_t seq = std::strtoull(line.c_str() + at + 8, &end, 10);
    const std::string rest = end;
    if (rest.find("safe torque") != std::string::npos)
      out.emplace_back(seq, "safe");
    else if (rest == ": ramping")
      out.emplace_back(seq, "ramping");
    else if (rest == ": running")
      out.emplace_back(seq, "running");
  }
  return out;
}

class NetworkNamespaces : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
    ASSERT_FALSE(toolPath("ip").empty() || toolPath("nft").empty())
        << "ip (iproute2) and nft (nftables) are needed";
  }
};

TEST_F(NetworkNamespaces, LockstepTorquesEqualTheLibraries) {
  Hosts h("ls", 231, lockstepStreams());
  runLockstep(h, 0);
}

TEST_F(NetworkNamespaces, LockstepWithPacketLossStillEqualsTheLibraries) {
  Hosts h("loss", 232, lockstepStreams());
  runLockstep(h, 5);
  long dropped = 0;
  for (const auto& host : kSystemHosts) dropped += h.net.dropped(host);
  EXPECT_GT(dropped, 0) << "the loss rules dropped nothing";
  std::printf(
      "5 %% loss: nftables dropped %ld datagrams into the processes' namespaces; lost to full "
      "socket buffers: %s\n",
      dropped, h.receiveBufferErrors().c_str());
}

// Experiment #2 in real time with 5 % loss into every process's namespace (from the first
// command on: 1 s before the scene moves), then an outage of the bridge's link (every datagram
// into its namespace dropped) longer than the watchdog.
TEST_F(NetworkNamespaces, RealTimeExp2WithPacketLossThenAnOutage) {
  // Scene time starts at the controller's first command (its first state); the scene moves
  // from 1 s to 5 s. The outage comes at 5.5 s, the run ends 1 s after it: however long
  // discovery took.
  constexpr long kOutageAtSceneCycle = 5500;
  constexpr long kRunAfterOutage = 1000;
  constexpr auto kOutage = std::chrono::milliseconds(150);
  const std::string bridge_cfg = source("tests/apps/netns/data/bridge_lossy_network.yaml");
  const bridge::BridgeConfig cfg = bridge::loadBridgeConfig(bridge_cfg);
  const std::string urdf = source("config/robots/justin19.urdf");
  Hosts h("rt", 231, node::RecordedStreams{});  // states, commands, reports: no pairs (8.7 kB a
                                                // sample) to keep up with
  // The control processes under SCHED_FIFO (--rt-priority), as on a robot. Time-shared on this
  // loaded 2-core machine, a process is descheduled for tens of ms at times and its commands
  // then reach the bridge too late: an outage of the command stream, but not the network's.
  const std::vector<std::string> rt = {"--rt-priority", "20"};
  h.start("collision_server", {"--robot", "justin19", rt[0], rt[1]});
  h.start("controller", {"--robot", urdf, "--scene", source("config/scenes/exp2.yaml"),
                         "--status-every", "1", rt[0], rt[1]});
  const auto monitor = h.start("monitor", {"--json"});
  ASSERT_NO_FATAL_FAILURE(waitForDiscovery(h));
  const controller::Scene scene = controller::loadScene(source("config/scenes/exp2.yaml"), 19);
  std::string q0;
  for (std::size_t k = 0; k < scene.q0.size(); ++k)
    q0 += (k ? "," : "") + std::to_string(scene.q0[k]);
  // Four joint_state readers: collision server, controller, monitor, the recorder.
  const auto bridge = h.start("sim_bridge", {"--robot", urdf, "--config", bridge_cfg, "--q0", q0,
                                             "--wait-subscribers", "4", rt[0], rt[1]});
  ASSERT_NO_FATAL_FAILURE(lossOnceRunning(h, 5));
  const std::uint64_t scene_start = h.rec->commands().begin()->first;
  ASSERT_TRUE(h.rec->waitForState(scene_start + kOutageAtSceneCycle, std::chrono::seconds(60)))
      << "the real-time run stalled";
  // The rule is in place from some time between t_on and t_down to some time between t_up
  // and t_off (each nft command is a process of its own): down at least t_up - t_down.
  const std::int64_t t_on = node::monotonicNs();
  h.net.setOutage("sim_bridge", true);
  const std::int64_t t_down = node::monotonicNs();
  std::this_thread::sleep_for(kOutage);
  const std::int64_t t_up = node::monotonicNs();
  h.net.setOutage("sim_bridge", false);
  const std::int64_t t_off = node::monotonicNs();
  ASSERT_TRUE(h.rec->waitForState(h.rec->newestState() + kRunAfterOutage, std::chrono::seconds(60)))
      << "the real-time run stalled";
  EXPECT_EQ(h.sys.stop(bridge, SIGINT), 0);
  // The bridge's last report (for the figures below; an earlier one will do).
  const std::uint64_t last_seq = h.rec->newestState();
  h.rec->waitForReport(
      "sim_bridge", [&](const msg::LatencyReport& r) { return r.cycles() > last_seq; },
      std::chrono::seconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));  // the monitor's next line
  h.sys.stop(monitor, SIGINT);

  const auto states = h.rec->states();
  ASSERT_FALSE(states.empty());
  // The recorder is the test's instrument (no loss on its link, SCHED_FIFO below the control
  // processes); on a machine where others run real-time processes above it, it can still fall
  // behind and miss states. What it shows is then checked on what it recorded; the watchdog's
  // behaviour is taken from the bridge's own account (its log).
  const std::uint64_t span = states.rbegin()->first - states.begin()->first + 1;
  std::string gaps;
  for (auto it = states.begin(), next = std::next(it); next != states.end(); ++it, ++next)
    if (next->first > it->first + 50 && gaps.size() < 400)
      gaps += " " + std::to_string(it->first) + ".." + std::to_string(next->first);
  const double coverage = static_cast<double>(states.size()) / static_cast<double>(span);
  ASSERT_GE(coverage, 0.5) << "the recorder missed most states: " << states.begin()->first << ".."
                           << states.rbegin()->first << ", gaps" << gaps
                           << "; lost to full socket buffers: " << h.receiveBufferErrors();
  // Where the bridge first ran the controller's commands (it starts in safe torque, then ramps).
  std::uint64_t first_running = 0;
  for (const auto& [seq, s] : states)
    if (s.bridge_mode() == static_cast<int>(bridge::BridgeMode::Running)) {
      first_running = seq;
      break;
    }
  ASSERT_GT(first_running, 0u) << "the bridge never ran the controller's commands";

  // 1. The hands never touch (every recorded state; the scene brings them close).
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  Distances distances(setup, "left_hand", "right_hand");
  ASSERT_TRUE(distances.valid());
  double min_hands = 1e9, min_pair = 1e9;
  for (const auto& [seq, s] : states) {
    const auto [hands, any] = distances(vec(s.q(), 19));
    min_hands = std::min(min_hands, hands);
    min_pair = std::min(min_pair, any);
  }
  EXPECT_GT(min_hands, 0.0) << "the hands touched";
  EXPECT_GT(min_pair, 0.0) << "two volumes touched";
  EXPECT_LT(min_hands, 0.15) << "the hands never came close: the scene did not run";

  // 2. Isolated drops never engage the watchdog, the outage does: in the bridge's log, safe
  //    torque exactly once, at a state taken while the link was down, then ramping and running.
  const auto changes = bridgeModeChanges(h.sys.path("sim_bridge.log"));
  std::vector<std::uint64_t> safe_at;
  for (const auto& [seq, mode] : changes)
    if (mode == "safe") safe_at.push_back(seq);
  std::string changes_text;
  for (const auto& [seq, mode] : changes) changes_text += " " + std::to_string(seq) + ":" + mode;
  ASSERT_EQ(safe_at.size(), 1u)
      << "the bridge went to safe torque " << safe_at.size()
      << " times; once expected, for the outage, which began at "
      << "state ~" << stateAt(states, t_on) << " (mode changes:" << changes_text
      << "; the others: isolated drops, or a process descheduled for longer than the watchdog)";
  const std::uint64_t tripped = safe_at.front();
  // When the bridge took that state: from the nearest recorded state's stamp (1 ms a cycle).
  auto near = states.lower_bound(tripped);
  if (near == states.end()) --near;
  const std::int64_t tripped_t =
      near->second.header().stamp_ns() -
      (static_cast<std::int64_t>(near->first) - static_cast<std::int64_t>(tripped)) * 1'000'000;
  EXPECT_GE(tripped_t, t_on - 5'000'000) << "safe torque before the outage";
  EXPECT_LE(tripped_t, t_off) << "safe torque only after the link was back";
  bool ramped = false, recovered = false;
  for (const auto& [seq, mode] : changes) {
    if (seq <= tripped) continue;
    ramped |= mode == "ramping";
    recovered = ramped && mode == "running";
  }
  EXPECT_TRUE(ramped && recovered) << "no ramp back to running after the outage";
  EXPECT_EQ(changes.back().second, "running") << "the bridge did not recover";
  // The recorded states agree: safe torque in and only in the outage (those recorded).
  long safe_before = 0, safe_during = 0;
  for (const auto& [seq, s] : states) {
    if (s.bridge_mode() != static_cast<int>(bridge::BridgeMode::Safe)) continue;
    if (seq > first_running && s.header().stamp_ns() < t_on) ++safe_before;
    if (seq >= tripped && s.header().stamp_ns() <= t_off + 50'000'000) ++safe_during;
  }
  EXPECT_EQ(safe_before, 0) << "recorded states in safe torque before the outage";
  // The longest run of states the controller did not answer (state lost on the way to it, or
  // the controller late): the margin of the watchdog against isolated drops.
  const auto commands = h.rec->commands();
  long longest_unanswered = 0, run = 0;
  for (const auto& [seq, s] : states) {
    if (seq <= first_running || s.header().stamp_ns() >= t_on) continue;
    run = commands.count(seq) ? 0 : run + 1;
    longest_unanswered = std::max(longest_unanswered, run);
  }

  // 3. The applied torque (state k+1's tau_measured) never changes faster than the rate limit.
  double worst_step = 0;
  const msg::JointState* prev = nullptr;
  for (const auto& [seq, s] : states) {
    if (prev && seq == prev->header().seq() + 1 && seq >= 2)
      for (std::size_t k = 0; k < 19; ++k)
        worst_step = std::max(worst_step, std::abs(s.tau_measured()[k] - prev->tau_measured()[k]));
    prev = &s;
  }
  EXPECT_LE(worst_step, cfg.torque_rate_limit * cfg.period + 1e-9);

  // 4. The monitor reports the loss and the latency.
  const MonitorSeen mon = readMonitor(h.sys.path("monitor.log"));
  EXPECT_GE(mon.lines, 5) << "too few monitor lines";
  EXPECT_GT(mon.max_lost, 0) << "the monitor reported no lost samples";
  EXPECT_GT(mon.max_gaps, 0) << "the monitor saw no gaps in the streams";
  EXPECT_GE(mon.lines_with_e2e, 3) << "the monitor reported no end-to-end latency";
  long dropped = 0;
  for (const auto& host : kSystemHosts) dropped += h.net.dropped(host);
  EXPECT_GT(dropped, 0);

  const auto reports = h.rec->reports();
  ASSERT_TRUE(reports.count("sim_bridge")) << "no latency report from the bridge";
  const msg::LatencyReport last = reports.at("sim_bridge");
  double p50 = 0, p99 = 0, mx = 0;
  long answered = 0;
  const long cycles = static_cast<long>(last.cycles());
  for (std::size_t i = 0; i < last.n_stages(); ++i)
    if (std::string(last.stages()[i].name().data()) == "e2e_all") {
      p50 = last.stages()[i].p50_us();
      p99 = last.stages()[i].p99_us();
      mx = last.stages()[i].max_us();
      answered = static_cast<long>(last.stages()[i].count());
    }
  std::printf(
      "real time, 5 %% loss: %ld datagrams dropped into the processes' namespaces; %.1f %% of %ld "
      "cycles got no command; "
      "monitor: samples_lost up to %ld (%s), stream gaps up to %ld\n",
      dropped,
      100.0 * static_cast<double>(cycles - answered) / static_cast<double>(std::max(cycles, 1L)),
      cycles, mon.max_lost, mon.lost_by.c_str(), mon.max_gaps);
  std::printf(
      "end-to-end latency across namespaces (whole run): p50 %.0f us, p99 %.0f us, max %.0f us; "
      "monitor per second: median p50 %.0f us, "
      "worst p99 %.0f us\n",
      p50, p99, mx, median(mon.e2e_p50),
      mon.e2e_p99.empty() ? 0.0 : *std::max_element(mon.e2e_p99.begin(), mon.e2e_p99.end()));
  std::printf(
      "hands: closest %.4f m, closest volume pair %.4f m; largest torque step %.3f Nm; longest run "
      "of unanswered states before the "
      "outage %ld (watchdog %d cycles)\n",
      min_hands, min_pair, worst_step, longest_unanswered, cfg.watchdog_cycles);
  std::printf("datagrams lost to full socket buffers: %s\n", h.receiveBufferErrors().c_str());
  std::printf(
      "outage of the bridge's link: at least %.0f ms, at most %.0f ms: safe torque from state %lu "
      "(%.0f ms after the rule was "
      "requested; %ld recorded states in safe torque), none before; ramping then running again\n",
      static_cast<double>(t_up - t_down) * 1e-6, static_cast<double>(t_off - t_on) * 1e-6,
      static_cast<unsigned long>(tripped), static_cast<double>(tripped_t - t_on) * 1e-6,
      safe_during);
  std::printf("recorder: %.1f %% of states %lu..%lu recorded%s\n", 100.0 * coverage,
              static_cast<unsigned long>(states.begin()->first),
              static_cast<unsigned long>(states.rbegin()->first),
              gaps.empty() ? "" : (", gaps" + gaps).c_str());
}

}  // namespace
}  // namespace tauguard::test

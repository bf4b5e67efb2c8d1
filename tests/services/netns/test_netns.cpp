// The services on separate hosts, emulated with Linux network namespaces (netns_lab.hpp): each
// process in its own namespace behind its own veth link, one Linux bridge between them, UDP
// only (participant profile tauguard_network: no shared memory; every namespace has its own
// interfaces, so Fast DDS sees separate hosts and uses no data sharing either).
//
//  - lockstep, no loss: the torques equal the in-process libraries' (1e-12), as in one namespace;
//  - lockstep, 5 % loss into every process's namespace: the same (the bridge offers a state
//    again until it is answered);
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

#include "collision_server/collision_model.hpp"
#include "collision_server/distance_query.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "netns_lab.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/node/node_runtime.hpp"
#include "system/system_harness.hpp"

namespace tauguard::test {
namespace {

constexpr const char* kProfile = "tauguard_network";
constexpr const char* kRecorderProfile = "tauguard_network_recorder";  // the same, deep socket buffers
constexpr int kObserverPriority = 10;
constexpr int kSteps = 300;
const std::string kReachScene = std::string(TAUGUARD_SOURCE_DIR) + "/tests/services/system/data/reach.yaml";
const std::vector<std::string> kHosts = {"sim_bridge", "collision_server", "controller", "monitor", "recorder"};
const std::vector<std::string> kSystemHosts = {"sim_bridge", "collision_server", "controller", "monitor"};

Eigen::VectorXd vec(const std::array<double, 64>& a, int n) { return Eigen::Map<const Eigen::VectorXd>(a.data(), n); }

/// The namespaces, the processes (each started in its own), and the recorder in its own; in
/// this order, so the recorder goes first and the namespaces last.
struct Hosts {
  Hosts(const std::string& tag, int domain) : net(tag, kHosts, domain), sys(domain) {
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
          dds::DdsOptions o = Recorder::options(domain);
          o.participant_profile = kRecorderProfile;
          rec = std::make_unique<Recorder>(o);  // its thread and Fast DDS's inherit the namespace and SCHED_FIFO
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
    for (const auto& host : kHosts) out += (out.empty() ? "" : ", ") + host + " " + std::to_string(net.udpReceiveBufferErrors(host));
    return out;
  }
  NetnsLab net;
  System sys;
  std::unique_ptr<Recorder> rec;
};

// ---------------------------------------------------------------------------------------------
// Lockstep: the checks of tests/services/system/test_pipeline.cpp (LockstepTorquesEqualTheLibraries).

/// Contact pairs and torques equal what the libraries compute in this process for the same
/// recorded states (to 1e-12). At least 90 % of the states from the first one compared on must
/// have been, and two thirds of all: a side may match its peer's endpoint a little after the
/// other side did (discovery is asynchronous), so the recorder can miss the first few states.
void expectPipelineMatchesLibraries(Recorder& rec, int steps) {
  const auto states = rec.states();
  const auto pairs = rec.pairs();
  const auto commands = rec.commands();
  const collision::RobotSetup setup = collision::loadRobot("justin19");
  const model::Model& m = setup.model;
  collision::CollisionData cd(m, setup.collision);
  const controller::Scene scene = controller::loadScene(kReachScene, m.nv);
  const controller::Config law = controller::loadConfigFile(scene.controller_config);
  controller::ControllerCore reference(m, law, &scene, 0.001, 2.0);
  double worst_tau = 0, worst_d = 0;
  int active = 0, compared = 0, first_compared = -1;
  for (int k = 0; k < steps; ++k) {
    const auto s = states.find(static_cast<std::uint64_t>(k));
    Eigen::VectorXd q(m.nv), qd = Eigen::VectorXd::Zero(m.nv);
    if (s != states.end()) {
      q = vec(s->second.q(), m.nv);
      qd = vec(s->second.dq(), m.nv);
    } else if (k == 0) {
      q = Eigen::Map<const Eigen::VectorXd>(scene.q0.data(), m.nv);
    } else {
      continue;
    }
    const collision::DistanceReport& r = collision::computeDistances(m, setup.collision, cd, q);
    controller::ContactReport report{std::span<const ContactPair>(r.pairs.data(), static_cast<std::size_t>(r.num_pairs)), r.reporting_distance,
                                     r.cutoff_distance, r.overflow};
    const Eigen::VectorXd& tau = reference.compute(static_cast<std::uint64_t>(k), q, qd, controller::Contacts::Fresh, report);
    for (int i = 0; i < reference.law().n_pairs; ++i) active += reference.law().pairs[static_cast<std::size_t>(i)].a_des > 0;
    const auto c = commands.find(static_cast<std::uint64_t>(k));
    const auto p = pairs.find(static_cast<std::uint64_t>(k));
    if (c == commands.end() || p == pairs.end()) continue;
    ASSERT_EQ(c->second.contacts(), 0) << "lockstep command " << k << " did not use the pairs of its state";
    ASSERT_EQ(static_cast<int>(p->second.n()), r.num_pairs) << "state " << k;
    for (int i = 0; i < r.num_pairs; ++i) {
      const auto& mp = p->second.pairs()[static_cast<std::size_t>(i)];
      const ContactPair& lp = r.pairs[static_cast<std::size_t>(i)];
      ASSERT_EQ(mp.link_a(), lp.link_a);
      ASSERT_EQ(mp.link_b(), lp.link_b);
      worst_d = std::max(worst_d, std::abs(mp.distance() - lp.distance));
      for (int a = 0; a < 3; ++a) worst_d = std::max({worst_d, std::abs(mp.point_a()[a] - lp.point_a[a]), std::abs(mp.normal()[a] - lp.normal[a])});
    }
    worst_tau = std::max(worst_tau, (tau - vec(c->second.tau(), m.nv)).cwiseAbs().maxCoeff());
    if (first_compared < 0) first_compared = k;
    ++compared;
  }
  EXPECT_GE(compared, (steps - std::max(first_compared, 0)) * 9 / 10) << "too few states recorded with their pairs and command";
  EXPECT_GE(compared, steps * 2 / 3) << "the recorder started recording late (first state compared: " << first_compared << ")";
  EXPECT_LE(worst_d, 1e-12);
  EXPECT_LE(worst_tau, 1e-12);
  EXPECT_GT(active, 0) << "the scene never activated a pair: the test would not exercise the law";
  std::printf("across namespaces: %d of %d states compared (from state %d), worst pair difference %.2e, worst torque difference %.2e Nm\n",
              compared, steps, first_compared, worst_d, worst_tau);
}

/// The bridge's last latency report: every state answered (no overrun), all cycles run.
void expectEveryStateAnswered(Recorder& rec, int steps) {
  ASSERT_TRUE(rec.waitForReport("sim_bridge", [&](const msg::LatencyReport& r) { return r.cycles() >= static_cast<std::uint64_t>(steps); },
                                std::chrono::seconds(20)))
      << "no final latency report from the bridge";
  const msg::LatencyReport r = rec.reports().at("sim_bridge");
  EXPECT_EQ(r.overruns(), 0u) << "the bridge gave up waiting for " << r.overruns() << " commands";
  EXPECT_EQ(r.cycles(), static_cast<std::uint64_t>(steps));
}

void runLockstep(Hosts& h) {
  h.start("collision_server", {"--robot", "justin19"});
  h.start("controller", {"--robot", source("config/robots/justin19.urdf"), "--scene", kReachScene, "--lockstep", "--status-every", "50"});
  // The recorder reads the pairs and the commands before the first state exists.
  ASSERT_TRUE(h.rec->waitForPairsAndCommandWriters(std::chrono::seconds(60))) << "the recorder did not discover the collision server and controller";
  const auto bridge = h.start("sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(), "--lockstep", "--steps",
                                             std::to_string(kSteps), "--wait-subscribers", "3"});
  ASSERT_TRUE(h.sys.waitExit(bridge, std::chrono::seconds(240))) << "the lockstep run did not finish";
  EXPECT_EQ(h.sys.child(bridge).exit_code, 0);
  expectEveryStateAnswered(*h.rec, kSteps);
  expectPipelineMatchesLibraries(*h.rec, kSteps);
}

// ---------------------------------------------------------------------------------------------
// Real time.

/// Distance between the volumes of two links (as tauguard demo's LinkDistance).
class LinkDistance {
 public:
  LinkDistance(const collision::RobotSetup& setup, const std::string& a, const std::string& b) : setup_(setup), data_(setup.model, setup.collision) {
    const int la = setup.model.linkIndex(a), lb = setup.model.linkIndex(b);
    auto linkOf = [&](int v) { return setup.collision.volumes[static_cast<std::size_t>(v)].link; };
    for (const auto& p : setup.collision.pairs)
      if ((linkOf(p.a) == la && linkOf(p.b) == lb) || (linkOf(p.a) == lb && linkOf(p.b) == la)) pairs_.push_back(p);
  }
  bool valid() const { return !pairs_.empty(); }
  double operator()(const Eigen::VectorXd& q) {
    collision::computeDistances(setup_.model, setup_.collision, data_, q);
    double d = std::numeric_limits<double>::infinity();
    for (const auto& p : pairs_) d = std::min(d, collision::pairDistance(setup_.collision, data_, p).distance);
    return d;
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
    for (const char* topic : {"joint_state", "torque_command", "contact_pairs"}) m.max_gaps = std::max(m.max_gaps, j["gaps"][topic].as<long>());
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

int countLines(const std::string& log, const std::string& text) {
  std::ifstream in(log);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.find(text) != std::string::npos;
  return n;
}

class NetworkNamespaces : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
    ASSERT_FALSE(toolPath("ip").empty() || toolPath("nft").empty()) << "ip (iproute2) and nft (nftables) are needed";
  }
};

TEST_F(NetworkNamespaces, LockstepTorquesEqualTheLibraries) {
  Hosts h("ls", 231);
  runLockstep(h);
}

TEST_F(NetworkNamespaces, LockstepWithPacketLossStillEqualsTheLibraries) {
  Hosts h("loss", 232);
  h.setLoss(5);
  runLockstep(h);
  long dropped = 0;
  for (const auto& host : kSystemHosts) dropped += h.net.dropped(host);
  EXPECT_GT(dropped, 0) << "the loss rules dropped nothing";
  std::printf("5 %% loss: nftables dropped %ld datagrams into the processes' namespaces; lost to full socket buffers: %s\n", dropped,
              h.receiveBufferErrors().c_str());
}

// Experiment #2 in real time with 5 % loss into every process's namespace, then an outage of
// the bridge's link (every datagram into its namespace dropped) longer than the watchdog.
TEST_F(NetworkNamespaces, RealTimeExp2WithPacketLossThenAnOutage) {
  // Scene time starts at the controller's first command (its first state); the scene moves
  // from 1 s to 5 s. The outage comes at 5.5 s, the run ends 1 s after it: however long
  // discovery took (under loss, a side may match its peer's endpoint seconds after the other).
  constexpr long kOutageAtSceneCycle = 5500;
  constexpr long kRunAfterOutage = 1000;
  constexpr auto kOutage = std::chrono::milliseconds(80);
  const std::string bridge_cfg = source("tests/services/netns/data/bridge_lossy_network.yaml");
  const bridge::BridgeConfig cfg = bridge::loadBridgeConfig(bridge_cfg);
  const std::string urdf = source("config/robots/justin19.urdf");
  Hosts h("rt", 231);
  h.setLoss(5);
  // The control processes under SCHED_FIFO (--rt-priority), as on a robot. Time-shared on this
  // loaded 2-core machine, a process is descheduled for tens of ms at times and its commands
  // then reach the bridge too late: an outage of the command stream, but not the network's.
  const std::vector<std::string> rt = {"--rt-priority", "20"};
  h.start("collision_server", {"--robot", "justin19", rt[0], rt[1]});
  h.start("controller", {"--robot", urdf, "--scene", source("config/scenes/exp2.yaml"), "--status-every", "1", rt[0], rt[1]});
  const auto monitor = h.start("monitor", {"--json"});
  const controller::Scene scene = controller::loadScene(source("config/scenes/exp2.yaml"), 19);
  std::string q0;
  for (std::size_t k = 0; k < scene.q0.size(); ++k) q0 += (k ? "," : "") + std::to_string(scene.q0[k]);
  // Four joint_state readers: collision server, controller, monitor, the recorder.
  const auto bridge = h.start("sim_bridge", {"--robot", urdf, "--config", bridge_cfg, "--q0", q0, "--wait-subscribers", "4", rt[0], rt[1]});
  ASSERT_TRUE(h.rec->waitForCommands([](const auto& c) { return !c.empty(); }, std::chrono::seconds(60))) << "the controller never answered";
  const std::uint64_t scene_start = h.rec->commands().begin()->first;
  ASSERT_TRUE(h.rec->waitForState(scene_start + kOutageAtSceneCycle, std::chrono::seconds(60))) << "the real-time run stalled";
  // The rule is in place from some time between t_on and t_down to some time between t_up
  // and t_off (each nft command is a process of its own): down at least t_up - t_down.
  const std::int64_t t_on = node::monotonicNs();
  h.net.setOutage("sim_bridge", true);
  const std::int64_t t_down = node::monotonicNs();
  std::this_thread::sleep_for(kOutage);
  const std::int64_t t_up = node::monotonicNs();
  h.net.setOutage("sim_bridge", false);
  const std::int64_t t_off = node::monotonicNs();
  ASSERT_TRUE(h.rec->waitForState(h.rec->newestState() + kRunAfterOutage, std::chrono::seconds(60))) << "the real-time run stalled";
  EXPECT_EQ(h.sys.stop(bridge, SIGINT), 0);
  // The bridge's last report (for the figures below; an earlier one will do).
  const std::uint64_t last_seq = h.rec->newestState();
  h.rec->waitForReport("sim_bridge", [&](const msg::LatencyReport& r) { return r.cycles() > last_seq; }, std::chrono::seconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));  // the monitor's next line
  h.sys.stop(monitor, SIGINT);

  const auto states = h.rec->states();
  ASSERT_FALSE(states.empty());
  const std::uint64_t span = states.rbegin()->first - states.begin()->first + 1;
  ASSERT_GE(states.size(), span * 98 / 100) << "the recorder (no loss on its link) missed states after it had matched the bridge";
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
  LinkDistance hands(setup, "left_hand", "right_hand");
  ASSERT_TRUE(hands.valid());
  double min_hands = 1e9;
  for (const auto& [seq, s] : states) min_hands = std::min(min_hands, hands(vec(s.q(), 19)));
  double min_pair = 1e9;
  for (const auto& [seq, p] : h.rec->pairs())
    for (std::uint32_t i = 0; i < p.n(); ++i) min_pair = std::min(min_pair, p.pairs()[i].distance());
  EXPECT_GT(min_hands, 0.0) << "the hands touched";
  EXPECT_GT(min_pair, 0.0) << "two volumes touched";
  EXPECT_LT(min_hands, 0.15) << "the hands never came close: the scene did not run";

  // 2. Isolated drops never engage the watchdog: no safe torque between the first running
  //    cycle and the outage; the outage does: safe torque, reported, then back to running.
  long safe_before = 0, safe_during = 0, ramping_after = 0;
  std::uint64_t first_safe = 0;
  std::int64_t first_safe_t = 0;
  for (const auto& [seq, s] : states) {
    const bool safe = s.bridge_mode() == static_cast<int>(bridge::BridgeMode::Safe);
    const std::int64_t t = s.header().stamp_ns();
    if (seq > first_running && t < t_on) safe_before += safe;
    if (t >= t_on && t <= t_off + 50'000'000) {
      safe_during += safe;
      if (safe && !first_safe) {
        first_safe = seq;
        first_safe_t = t;
      }
    }
    if (first_safe && seq > first_safe) ramping_after += s.bridge_mode() == static_cast<int>(bridge::BridgeMode::Ramping);
  }
  // The longest run of states the controller did not answer (state lost on the way to it, or
  // the controller late): the margin of the watchdog against isolated drops.
  const auto commands = h.rec->commands();
  long longest_unanswered = 0, run = 0;
  for (const auto& [seq, s] : states) {
    if (seq <= first_running || s.header().stamp_ns() >= t_on) continue;
    run = commands.count(seq) ? 0 : run + 1;
    longest_unanswered = std::max(longest_unanswered, run);
  }
  EXPECT_EQ(safe_before, 0) << "the watchdog engaged on isolated drops";
  EXPECT_GT(safe_during, 0) << "an outage of " << kOutage.count() << " ms (watchdog " << cfg.watchdog_cycles << " cycles) did not engage safe torque";
  EXPECT_LE(first_safe_t, t_off) << "safe torque only after the link was back";
  EXPECT_GT(ramping_after, 0) << "no ramp back to the commanded torque after the outage";
  EXPECT_EQ(states.rbegin()->second.bridge_mode(), static_cast<int>(bridge::BridgeMode::Running)) << "the bridge did not recover";
  EXPECT_EQ(countLines(h.sys.path("sim_bridge.log"), "safe torque"), 1) << "the bridge's log reports safe torque once, for the outage";

  // 3. The applied torque (state k+1's tau_measured) never changes faster than the rate limit.
  double worst_step = 0;
  const msg::JointState* prev = nullptr;
  for (const auto& [seq, s] : states) {
    if (prev && seq == prev->header().seq() + 1 && seq >= 2)
      for (std::size_t k = 0; k < 19; ++k) worst_step = std::max(worst_step, std::abs(s.tau_measured()[k] - prev->tau_measured()[k]));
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
  std::printf("real time, 5 %% loss: %ld datagrams dropped into the processes' namespaces; %.1f %% of %ld cycles got no command; "
              "monitor: samples_lost up to %ld (%s), stream gaps up to %ld\n",
              dropped, 100.0 * static_cast<double>(cycles - answered) / static_cast<double>(std::max(cycles, 1L)), cycles, mon.max_lost, mon.lost_by.c_str(), mon.max_gaps);
  std::printf("end-to-end latency across namespaces (whole run): p50 %.0f us, p99 %.0f us, max %.0f us; monitor per second: median p50 %.0f us, "
              "worst p99 %.0f us\n",
              p50, p99, mx, median(mon.e2e_p50), mon.e2e_p99.empty() ? 0.0 : *std::max_element(mon.e2e_p99.begin(), mon.e2e_p99.end()));
  std::printf("hands: closest %.4f m, closest volume pair %.4f m; largest torque step %.3f Nm; longest run of unanswered states before the "
              "outage %ld (watchdog %d cycles)\n",
              min_hands, min_pair, worst_step, longest_unanswered, cfg.watchdog_cycles);
  std::printf("datagrams lost to full socket buffers: %s\n", h.receiveBufferErrors().c_str());
  std::printf("outage of the bridge's link: at least %.0f ms, at most %.0f ms: %ld states in safe torque from state %lu (%.0f ms after the rule "
              "was requested), none before; ramping then running again\n",
              static_cast<double>(t_up - t_down) * 1e-6, static_cast<double>(t_off - t_on) * 1e-6, safe_during, static_cast<unsigned long>(first_safe),
              static_cast<double>(first_safe_t - t_on) * 1e-6);
}

}  // namespace
}  // namespace tauguard::test

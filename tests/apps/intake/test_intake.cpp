// Nobody else commands the robot (issue 13 §1-2), with security off (defence in depth): real
// processes, real Fast DDS, and an intruder process of its own without special rights
// (tauguard_intruder). The control streams accept only their legitimate writer, pinned by
// participant name; the intruder's answers, floods and spoofed states are dropped in the
// receive thread, counted, and raise the alarm. DDS domains 160-169.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>

#include "robot_bridge/bridge_core.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/apps/system/library_check.hpp"
#include "tests/apps/system/system_harness.hpp"

namespace {

using namespace tauguard;
using namespace tauguard::test;
using namespace std::chrono_literals;

const std::string kUrdf = source("config/robots/justin19.urdf");
const std::string kScene = source("tests/apps/system/data/reach.yaml");
constexpr auto kDiscovery = std::chrono::seconds(120);

std::size_t startIntruder(System& sys, std::vector<std::string> args) {
  launch::ProcessSpec s = launch::silent(launch::service("intruder", std::move(args)));
  s.program = std::string(TAUGUARD_BINARY_DIR) + "/tests/tauguard_intruder";
  return sys.launcher().start(s);
}

std::string readLog(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int countOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// The applied torque of state k+1 (the sim bridge reports what it applied in tau_measured)
/// against the controller's command for state k, saturated to the effort limits, in every cycle
/// in Running mode whose step is within the rate limit (there the bridge applies the command
/// as it is). Returns the cycles compared; fails on the first that differs.
int expectAppliedIsTheControllers(const std::map<std::uint64_t, msg::JointState>& states,
                                  const std::map<std::uint64_t, msg::TorqueCommand>& commands,
                                  const model::Model& m, const bridge::BridgeConfig& cfg,
                                  int steps) {
  const double max_step = cfg.torque_rate_limit * cfg.period;
  int compared = 0;
  for (int k = 0; k + 1 < steps; ++k) {
    const auto s0 = states.find(static_cast<std::uint64_t>(k));
    const auto s1 = states.find(static_cast<std::uint64_t>(k + 1));
    const auto c = commands.find(static_cast<std::uint64_t>(k));
    if (s0 == states.end() || s1 == states.end() || c == commands.end()) continue;
    if (s1->second.bridge_mode() != static_cast<int>(bridge::BridgeMode::Running)) continue;
    bool limited = false;
    Eigen::VectorXd expected(m.nv);
    for (int j = 0; j < m.nv; ++j) {
      const double e = m.joints[static_cast<std::size_t>(j)].effort_limit;
      expected[j] = std::clamp(c->second.tau()[static_cast<std::size_t>(j)], -e, e);
      limited = limited ||
                std::abs(expected[j] - s0->second.tau_measured()[static_cast<std::size_t>(j)]) >
                    max_step * (1 - 1e-9);
    }
    if (limited) continue;
    for (int j = 0; j < m.nv; ++j) {
      const double applied = s1->second.tau_measured()[static_cast<std::size_t>(j)];
      if (std::abs(applied - expected[j]) > 1e-12) {
        ADD_FAILURE() << "cycle " << k << " joint " << j << ": applied " << applied
                      << " Nm, the controller commanded " << expected[j] << " Nm";
        return compared;
      }
    }
    ++compared;
  }
  return compared;
}

/// Counts every torque_command on the wire (every writer) whose stamp is negative: the answer
/// to one of the intruder's spoofed states.
class SpoofAnswers {
 public:
  explicit SpoofAnswers(tauguard::dds::Participant& p)
      : reader_(p, "torque_command", "recorder.torque_command"), thread_([this] {
          msg::TorqueCommand c;
          while (!stop_) {
            reader_.waitForData(std::chrono::milliseconds(5));
            while (reader_.take(c)) {
              ++seen_;
              if (c.header().stamp_ns() < 0) ++spoof_answers_;
            }
          }
        }) {}
  ~SpoofAnswers() {
    stop_ = true;
    thread_.join();
  }
  long seen() const { return seen_; }
  long spoofAnswers() const { return spoof_answers_; }

 private:
  tauguard::dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType> reader_;
  std::atomic<bool> stop_{false};
  std::atomic<long> seen_{0}, spoof_answers_{0};
  std::thread thread_;
};

/// Counts every joint_state of the bridge's writer by seq (a lockstep state offered again after
/// 50 ms without its answer arrives twice).
class StateOffers {
 public:
  explicit StateOffers(tauguard::dds::Participant& p)
      : reader_(p, "joint_state", "recorder.joint_state",
                tauguard::dds::controlStreamPin(p.options(), "joint_state"),
                tauguard::dds::Delivery::Mailbox),
        thread_([this] {
          msg::JointState s;
          while (!stop_) {
            reader_.waitForData(std::chrono::milliseconds(5));
            while (reader_.take(s)) {
              std::lock_guard<std::mutex> lock(mutex_);
              ++offers_[s.header().seq()];
            }
          }
        }) {}
  ~StateOffers() {
    stop_ = true;
    thread_.join();
  }
  /// States offered more than once, and states seen.
  std::pair<long, long> resentAndSeen() {
    std::lock_guard<std::mutex> lock(mutex_);
    long resent = 0;
    for (const auto& [seq, n] : offers_) resent += n > 1;
    return {resent, static_cast<long>(offers_.size())};
  }

 private:
  tauguard::dds::Reader<msg::JointState, msg::JointStatePubSubType> reader_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::map<std::uint64_t, int> offers_;
  std::thread thread_;
};

// The intruder answers every state with plausible torques (holding the measured torque),
// floods torque_command at 20 kHz (NaN and plausible alternately), sends a spoofed joint_state
// (real header, shifted q) for every genuine one, joint_states of another bridge session
// at 1 kHz, and bad contact reports for the newest state at 1 kHz (every distance -10 m, empty,
// seq 2^62, in turn: they made the controller command 61 857 Nm, switched collision avoidance
// off, and locked the lower tasks, issue 13). The controller drops the reports as the
// intruder's (counted, ALERT contact_pairs) and its torques stay the libraries' (no lock-out). In a
// lockstep run: the applied torque is the controller's in every compared cycle, the controller's
// torques equal the libraries', no spoofed state is answered, the controller sees one bridge
// session, >= 99 % of the states are answered on their first offer (a displaced command would make
// the bridge offer its state again after 50 ms), and each process counts the intruder and names it
// in latency_report.
TEST(Intake, IntruderAnswersFloodsAndSpoofsAreDroppedAndAlarmed) {
  constexpr int kSteps = 1500;
  System sys(160);
  Recorder rec(sys.domain());
  sys.start("collision_server", {"--robot", "justin19"});
  sys.start("controller",
            {"--robot", kUrdf, "--scene", kScene, "--lockstep", "--status-every", "50"});
  ASSERT_TRUE(rec.waitForPairsAndCommandWriters(kDiscovery))
      << "the recorder did not discover the collision server and controller";
  // On the recorder's participant as it is after the discovery wait (which may recreate it).
  SpoofAnswers spoof_answers(rec.participant());
  StateOffers offers(rec.participant());
  const auto intruder = startIntruder(sys, {"--answer", "hold", "--flood", "20000", "--spoof-state",
                                            "--foreign-bridge", "1000", "--bad-pairs", "1000"});
  // joint_state readers: cs, controller, the recorder, StateOffers and the intruder.
  const auto bridge =
      sys.start("sim_bridge", {"--robot", kUrdf, "--q0", homePosture(), "--lockstep", "--steps",
                               std::to_string(kSteps), "--wait-subscribers", "5"});
  ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(600))) << "the lockstep run did not end";
  EXPECT_EQ(sys.child(bridge).exit_code, 0);
  // The last reports (the bridge publishes its own at the end; the others once a second).
  for (const char* p : {"controller", "collision_server"})
    EXPECT_TRUE(rec.waitForReport(
        p, [](const msg::LatencyReport& r) { return r.intruder_samples() > 100; }, kDiscovery))
        << p << " never counted the intruder's joint_states";
  ASSERT_TRUE(rec.waitForReport(
      "sim_bridge", [](const msg::LatencyReport& r) { return r.cycles() >= kSteps; }, kDiscovery));
  sys.stop(intruder, SIGTERM);
  ASSERT_TRUE(sys.waitExit(intruder, std::chrono::seconds(30)));
  const std::string intruder_log = readLog(sys.path("intruder.log"));
  std::printf("intruder: %s", intruder_log.substr(intruder_log.rfind("{\"participant\"")).c_str());

  const auto reports = rec.reports();
  const msg::LatencyReport& br = reports.at("sim_bridge");
  EXPECT_GT(br.intruder_samples(), static_cast<std::uint64_t>(kSteps))
      << "the bridge did not count the intruder's commands";
  EXPECT_EQ(br.intruder_writers(), 1u);
  EXPECT_STREQ(br.intruder_participant().data(), "intruder");
  EXPECT_STREQ(br.intruder_topic().data(), "torque_command");
  EXPECT_EQ(std::strlen(br.intruder_guid().data()), 33u) << br.intruder_guid().data();
  EXPECT_EQ(br.writer_pin(), 0) << "the controller's writer stays pinned";
  EXPECT_EQ(br.samples_invalid(), 0u) << "the NaN flood must be dropped as the intruder's, before "
                                         "any validity check";
  const msg::LatencyReport& ct = reports.at("controller");
  EXPECT_STREQ(ct.intruder_participant().data(), "intruder");
  const std::string ct_topic = ct.intruder_topic().data();  // the newest drop's stream
  EXPECT_TRUE(ct_topic == "joint_state" || ct_topic == "contact_pairs") << ct_topic;
  EXPECT_EQ(ct.intruder_writers(), 2u)
      << "the controller drops the intruder's joint_state writer and its contact_pairs writer";

  // The bad contact reports were sent, and the controller refused them as the intruder's:
  // counted (above: its second dropping writer) and alarmed with the intruder's name.
  for (const char* kind : {"negative_distance_reports", "empty_reports", "future_seq_reports"}) {
    const std::regex sent(std::string("\"") + kind + "\":([0-9]+)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(intruder_log, m, sent)) << kind << " in " << intruder_log;
    EXPECT_GT(std::stol(m[1]), 10) << kind;
  }
  EXPECT_NE(readLog(sys.path("controller.log")).find("ALERT contact_pairs: "), std::string::npos)
      << "no ALERT line for the intruder's contact reports in the controller's log";

  // The alarm's log line, rate-limited.
  const std::string bridge_log = readLog(sys.path("sim_bridge.log"));
  const int alerts = countOf(bridge_log, "ALERT torque_command");
  EXPECT_GE(alerts, 1) << "no ALERT line in the bridge's log";
  EXPECT_LE(alerts, 2 + static_cast<int>(br.uptime_ns() / 1'000'000'000))
      << "the alarm is not rate limited";

  // The applied torques are the controller's, and the controller's are the libraries'.
  const model::Model m = model::loadUrdfFile(kUrdf);
  const bridge::BridgeConfig cfg = bridge::loadBridgeConfig(source("config/bridge.yaml"));
  const auto states = rec.states();
  const auto commands = rec.commands();
  const int compared = expectAppliedIsTheControllers(states, commands, m, cfg, kSteps);
  EXPECT_GE(compared, kSteps / 2) << "too few cycles compared";
  // The test's recorder is flooded too (it reads torque_command and joint_state, and its receive
  // thread takes the flood): it kept 71-90 % of the states it records in peace in the runs seen;
  // every state it did record is compared, at least half of the run.
  expectPipelineMatchesLibraries(rec.recorder(), kSteps, kScene, "under attack", 0.5, false, 0.5);

  // The spoofed states were not answered; the foreign session caused no churn.
  EXPECT_GT(spoof_answers.seen(), kSteps);
  EXPECT_EQ(spoof_answers.spoofAnswers(), 0) << "the controller answered a spoofed joint_state";
  const std::string controller_log = readLog(sys.path("controller.log"));
  EXPECT_LE(countOf(controller_log, "a new bridge session"), 1)
      << "the intruder's bridge_id put the controller into new-session churn";
  const auto [resent, seen] = offers.resentAndSeen();
  const double first_offer = 1.0 - static_cast<double>(resent) / static_cast<double>(seen);
  // The figure is >= 99 % (printed below; measured 99.2-100 % under load 15, docs/dds.md).
  // A command displaced by the flood from a keep-last history would fail most offers (the flood
  // outnumbers the commands 5-20 to 1); a resend also follows a controller starved for 50 ms by a
  // loaded machine, which is not a displacement. So the test holds the line at 95 %: it fails on
  // displacement, not on the CI machine's load.
  EXPECT_GE(first_offer, 0.95) << resent << " of " << seen << " states offered again";
  std::printf(
      "under attack: %d cycles compared, applied == the controller's in all; %ld of %ld states "
      "answered on the first offer (%.2f %%); bridge dropped %lu intruder commands, controller "
      "%lu intruder states, collision server %lu\n",
      compared, seen - resent, seen, 100 * first_offer,
      static_cast<unsigned long>(br.intruder_samples()),
      static_cast<unsigned long>(ct.intruder_samples()),
      static_cast<unsigned long>(reports.at("collision_server").intruder_samples()));
}

// A second process with the controller's name answers the states too: neither is trusted
// (the bridge falls into safe torque, the report says ambiguous, the log names a GUID) until
// the operator names the genuine writer: the bridge restarted with --trust-writer accepts it
// while the impostor is still there.
TEST(Intake, TwoControllersAtOnceNeitherIsTrustedUntilTheOperatorChooses) {
  System sys(161);
  Recorder rec(sys.domain());
  sys.start("collision_server", {"--robot", "justin19"});
  sys.start("controller", {"--robot", kUrdf, "--scene", kScene});
  ASSERT_TRUE(rec.waitForPairsAndCommandWriters(kDiscovery));
  const auto bridge = sys.start("sim_bridge", {"--robot", kUrdf, "--q0", homePosture()});
  auto mode = [&](bridge::BridgeMode want) {
    return [want](const msg::LatencyReport& r) { return r.mode() == static_cast<int>(want); };
  };
  ASSERT_TRUE(rec.waitForReport("sim_bridge", mode(bridge::BridgeMode::Running), kDiscovery))
      << "the bridge never ran on the controller's commands";
  // The genuine writer, from the bridge's log.
  std::string genuine;
  {
    const std::regex accepted(
        "torque_command: accepting writer ([0-9a-f]{24}\\.[0-9a-f]{8}) of participant "
        "'controller'");
    std::smatch m;
    const std::string log = readLog(sys.path("sim_bridge.log"));
    ASSERT_TRUE(std::regex_search(log, m, accepted)) << "no accepted writer in the bridge's log";
    genuine = m[1];
  }
  const auto impostor = startIntruder(sys, {"--name", "controller", "--answer", "zero"});
  EXPECT_TRUE(rec.waitForReport(
      "sim_bridge", [](const msg::LatencyReport& r) { return r.writer_pin() == 2; }, kDiscovery))
      << "two writers named controller: the bridge's report never said ambiguous";
  EXPECT_TRUE(rec.waitForReport("sim_bridge", mode(bridge::BridgeMode::Safe), kDiscovery))
      << "neither controller may be trusted: the bridge must fall into safe torque";
  {
    const auto r = rec.reports().at("sim_bridge");
    EXPECT_STREQ(r.intruder_participant().data(), "controller");
    EXPECT_GT(r.intruder_samples(), 0u);
  }
  const std::string log = readLog(sys.path("sim_bridge.log"));
  EXPECT_NE(log.find("ALERT torque_command: two writers claim to be the legitimate one"),
            std::string::npos);
  EXPECT_NE(log.find("--trust-writer torque_command=GUID"), std::string::npos);

  // The operator's choice: the bridge again, trusting the genuine writer.
  EXPECT_EQ(sys.stop(bridge, SIGTERM), 0);
  const auto trusted = sys.start(
      "sim_bridge",
      {"--robot", kUrdf, "--q0", homePosture(), "--trust-writer", "torque_command=" + genuine},
      "sim_bridge_trusted");
  EXPECT_TRUE(rec.waitForReport(
      "sim_bridge",
      [](const msg::LatencyReport& r) {
        return r.mode() == static_cast<int>(bridge::BridgeMode::Running) && r.writer_pin() == 0 &&
               r.intruder_samples() > 100;
      },
      kDiscovery))
      << "with --trust-writer the bridge must run on the genuine controller, the impostor "
         "dropped";
  const auto r = rec.reports().at("sim_bridge");
  EXPECT_STREQ(r.intruder_participant().data(), "controller");
  EXPECT_NE(std::string(r.intruder_guid().data()), genuine);
  std::printf("impostor dropped by the trusting bridge: %lu samples (writer %s); genuine %s\n",
              static_cast<unsigned long>(r.intruder_samples()), r.intruder_guid().data(),
              genuine.c_str());
  sys.stop(impostor, SIGTERM);
  sys.stop(trusted, SIGTERM);
}

}  // namespace

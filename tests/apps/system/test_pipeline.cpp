// The services as users run them: sim_bridge (or robot_bridge + a UDP robot), collision_server
// and controller as separate processes, real Fast DDS, each test on its own domain. Nothing is
// mocked; the reference is the in-process libraries fed the recorded states.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <regex>

#include "services/collision/collision_model.hpp"
#include "collision_server/distance_query.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "library_check.hpp"
#include "system_harness.hpp"

namespace tauguard::test {
namespace {

constexpr int kSteps = 300;
const std::string kScene = std::string(TAUGUARD_SOURCE_DIR) + "/tests/apps/system/data/reach.yaml";

TEST(Pipeline, LockstepTorquesEqualTheLibraries) {
  System sys(211);
  Recorder rec(sys.domain());
  sys.start("collision_server", {"--robot", "justin19"});
  sys.start("controller", {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene,
                           "--lockstep", "--status-every", "50"});
  // Discovery before the run (the bridge waits only for joint_state readers): a recorder that
  // matched the pairs writer late would miss the pairs of a 300-state run.
  ASSERT_TRUE(rec.waitForPairsAndCommandWriters(std::chrono::seconds(60)))
      << "the recorder did not discover the collision server and controller";
  const auto bridge = sys.start(
      "sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(),
                     "--lockstep", "--steps", std::to_string(kSteps), "--wait-subscribers", "3"});
  ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(240))) << "the lockstep run did not finish";
  EXPECT_EQ(sys.child(bridge).exit_code, 0);
  rec.settleAfterLockstep(kSteps);
  expectEveryStateAnswered(rec.recorder(), kSteps);
  expectPipelineMatchesLibraries(rec.recorder(), kSteps, kScene, "pipeline");
}

TEST(Pipeline, ForeignInvalidSamplesAreDroppedCountedAndChangeNothing) {
  System sys(212);
  Recorder rec(sys.domain());
  // A foreign participant floods the control topics with NaN and wrong-size samples, joint_state
  // in the deferred partition too (the collision server's: docs/dds.md).
  dds::Writer<msg::JointState, msg::JointStatePubSubType> bad_states(rec.participant(),
                                                                     "joint_state");
  dds::Writer<msg::JointState, msg::JointStatePubSubType> bad_deferred_states(
      rec.participant(), "joint_state", "", dds::Partition::Deferred);
  dds::Writer<msg::TorqueCommand, msg::TorqueCommandPubSubType> bad_commands(rec.participant(),
                                                                             "torque_command");
  std::atomic<bool> flooding{true};
  std::atomic<long> sent{0};
  std::thread flood([&] {
    msg::JointState js;
    msg::TorqueCommand tc;
    std::uint64_t i = 0;
    while (flooding) {
      js.header().seq(i);
      js.n(i % 2 ? 19 : 7);  // NaN at the right size, or the wrong size
      js.q()[3] = std::nan("");
      bad_states.write(js);
      bad_deferred_states.write(js);
      tc.header().seq(i);
      tc.n(i % 2 ? 19 : 12);
      tc.tau()[0] = i % 2 ? std::numeric_limits<double>::infinity() : 1.0;
      bad_commands.write(tc);
      ++i;
      ++sent;
      std::this_thread::sleep_for(std::chrono::microseconds(700));
    }
  });
  sys.start("collision_server", {"--robot", "justin19"});
  sys.start("controller", {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene,
                           "--lockstep", "--status-every", "50"});
  const auto bridge =
      sys.start("sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0",
                               homePosture(), "--lockstep", "--steps",
                               std::to_string(kSteps + 1500), "--wait-subscribers", "3"});
  // Latency reports are published once a second: wait until every process has counted drops.
  // The flood's writer is not the stream's legitimate one: its samples are dropped as an
  // intruder's in the receive thread (services/dds/writer_pin.hpp), before any validity check.
  for (const char* p : {"sim_bridge", "controller", "collision_server"}) {
    EXPECT_TRUE(rec.waitForReport(
        p, [](const msg::LatencyReport& r) { return r.intruder_samples() > 0; },
        std::chrono::seconds(120)))
        << p << " never reported dropped intruder samples";
  }
  flooding = false;
  flood.join();
  ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(240)));
  rec.settleAfterLockstep(kSteps + 1500);
  for (const auto& [seq, s] : rec.states())
    for (int k = 0; k < 19; ++k)
      ASSERT_TRUE(std::isfinite(s.tau_measured()[static_cast<std::size_t>(k)]))
          << "a non-finite torque was applied";
  // The controller's answers are exactly the libraries' for the real states.
  expectEveryStateAnswered(rec.recorder(), kSteps + 1500);
  // The recorder's receive thread also takes the flood (its participant writes it): it kept 232
  // of 300 states once in CI, and once began only at state 151 (of 300 compared then). Every
  // state it recorded of the whole run is compared; half must be recorded.
  expectPipelineMatchesLibraries(rec.recorder(), kSteps + 1500, kScene, "pipeline", 0.5, false,
                                 0.5);
  EXPECT_GT(sent.load(), 100);
}

TEST(Pipeline, KilledControllerMeansSafeTorqueThenControlResumesWithinTheRateLimit) {
  System sys(213);
  Recorder rec(sys.domain());
  const std::string bridge_cfg = source("tests/apps/system/data/bridge_fast_watchdog.yaml");
  const bridge::BridgeConfig cfg = bridge::loadBridgeConfig(bridge_cfg);
  sys.start("collision_server", {"--robot", "justin19"});
  auto ctrl =
      sys.start("controller",
                {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene, "--lockstep"},
                "controller_1");
  const auto bridge = sys.start(
      "sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(),
                     "--lockstep", "--config", bridge_cfg, "--wait-subscribers", "3"});
  ASSERT_TRUE(rec.waitForState(250, std::chrono::seconds(120)));
  sys.stop(ctrl, SIGKILL);
  ASSERT_TRUE(rec.waitForState(350, std::chrono::seconds(120)));
  sys.start("controller",
            {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene, "--lockstep"},
            "controller_2");
  // Run until the new controller has answered 300 states after state 400 (however long its
  // start takes here).
  EXPECT_TRUE(rec.waitForCommands(
      [](const auto& c) {
        int after = 0;
        for (auto it = c.rbegin(); it != c.rend() && it->first > 400; ++it) ++after;
        return after > 300;
      },
      std::chrono::seconds(180)))
      << "the new controller did not take over";
  EXPECT_EQ(sys.stop(bridge, SIGINT), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto states = rec.states();
  const auto commands = rec.commands();
  // The bridge's own account of the trip: "state N: no valid command for W cycles": the last
  // command it applied was state N - W's. A SIGKILL can land between the controller's sends of
  // one command to its readers (one write, one send per reader, in no set order): the recorder
  // may have missed the last command the bridge applied, or have the one after it, the bridge
  // never got (seen once, under 3 system tests at once on 2 cores), but none later.
  const std::string bridge_log = sys.log("sim_bridge");
  std::smatch trip;
  ASSERT_TRUE(std::regex_search(bridge_log, trip,
                                std::regex("state ([0-9]+): no valid command for ([0-9]+) cycles")))
      << "the bridge never logged its watchdog trip";
  const std::uint64_t trip_state = std::stoull(trip[1].str());
  const std::uint64_t cycles_without = std::stoull(trip[2].str());
  EXPECT_EQ(cycles_without, static_cast<std::uint64_t>(cfg.watchdog_cycles))
      << "the watchdog tripped after another number of cycles than configured";
  const std::uint64_t last = trip_state - cycles_without;  // the last command applied
  std::uint64_t last_recorded = 0;
  for (const auto& [seq, c] : commands)
    if (seq <= 350) last_recorded = std::max(last_recorded, seq);
  EXPECT_LE(last_recorded, last + 1)
      << "the recorder saw commands after the one the kill interrupted, which the bridge says it "
         "never had";
  std::uint64_t first_safe = 0;
  for (const auto& [seq, s] : states)
    if (seq > last && s.bridge_mode() == static_cast<int>(bridge::BridgeMode::Safe)) {
      first_safe = seq;
      break;
    }
  ASSERT_GT(first_safe, last) << "the bridge never went to safe torque";
  // State k reports the mode after cycle k-1: safe at the watchdog_cycles-th cycle without a
  // command.
  EXPECT_LE(first_safe - last, static_cast<std::uint64_t>(cfg.watchdog_cycles) + 1)
      << "safe torque later than " << cfg.watchdog_cycles << " periods";
  // The new controller takes over: running again by the end, commands answered.
  EXPECT_EQ(states.rbegin()->second.bridge_mode(), static_cast<int>(bridge::BridgeMode::Running));
  int answered_after = 0;
  for (const auto& [seq, c] : commands) answered_after += seq > 400;
  EXPECT_GT(answered_after, 250);
  // The applied torque never changes faster than the rate limit (tau_measured = applied torque).
  // State 0 reports no torque yet (the bridge's first cycle starts from the safe torque), so
  // steps are compared from state 1 on.
  const double max_step = cfg.torque_rate_limit * cfg.period + 1e-9;
  double worst = 0;
  const msg::JointState* prev = nullptr;
  for (const auto& [seq, s] : states) {
    if (prev && seq == prev->header().seq() + 1 && seq >= 2)
      for (int k = 0; k < 19; ++k)
        worst = std::max(worst, std::abs(s.tau_measured()[static_cast<std::size_t>(k)] -
                                         prev->tau_measured()[static_cast<std::size_t>(k)]));
    prev = &s;
  }
  EXPECT_LE(worst, max_step);
  std::printf(
      "controller killed after state %lu; safe torque reported at state %lu; largest torque step "
      "%.4f Nm (limit %.4f)\n",
      static_cast<unsigned long>(last), static_cast<unsigned long>(first_safe), worst, max_step);
}

TEST(Pipeline, WithoutContactPairsTheControllerLocksLowerTasksThenRecovers) {
  System sys(214);
  Recorder rec(sys.domain());
  // Within the report reach the controller checks at start-up (docs/collision.md "Report
  // reach"): 0.13 m + 2 x 1 ms x 24.9 m/s <= the 0.19 m reporting distance.
  constexpr int kMaxAge = 2;
  auto cs = sys.start("collision_server", {"--robot", "justin19"}, "collision_server_1");
  sys.start("controller",
            {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene,
             "--max-contact-age", std::to_string(kMaxAge), "--contact-budget-us", "400"});
  // The state goes to the collision server before the command wait, so that the controller's
  // contact budget can see the state's own report (fresh pairs, below): docs/dds.md.
  const auto bridge = sys.start(
      "sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(),
                     "--wait-subscribers", "3", "--state-to-collision-early"});
  ASSERT_TRUE(rec.waitForState(1500, std::chrono::seconds(60)));
  sys.stop(cs, SIGINT);
  ASSERT_TRUE(rec.waitForState(2600, std::chrono::seconds(60)));
  sys.start("collision_server", {"--robot", "justin19"}, "collision_server_2");
  // Run until 300 commands used fresh pairs again (however long the new server's start takes here).
  EXPECT_TRUE(rec.waitForCommands(
      [](const auto& c) {
        int fresh = 0;
        for (auto it = c.rbegin(); it != c.rend() && it->first > 2600; ++it)
          fresh += it->second.contacts() == 0;
        return fresh > 300;
      },
      std::chrono::seconds(180)))
      << "fresh contact pairs did not come back";
  EXPECT_EQ(sys.stop(bridge, SIGINT), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto commands = rec.commands();
  // From the commands' own account: the first one after the stop that did not use fresh pairs
  // (aged), the first that had none (locked), and the first fresh one after the restart.
  // An isolated late pairs sample on a loaded machine also makes a command "aged": the
  // outage starts where the run of non-fresh commands that ends in the first locked one starts.
  std::uint64_t first_aged = 0, first_none = 0, resumed = 0, run_start = 0;
  for (const auto& [seq, c] : commands) {
    if (seq < 1500) continue;
    if (c.contacts() == 0)
      run_start = 0;
    else if (!run_start)
      run_start = seq;
    if (!first_none && c.contacts() == 2) {
      first_none = seq;
      first_aged = run_start;
    }
    if (first_none && !resumed && c.contacts() != 2) resumed = seq;  // pairs again (aged or fresh)
  }
  ASSERT_GT(first_aged, 0u) << "the stop of the collision server went unnoticed";
  ASSERT_GT(first_none, 0u) << "lower-priority tasks were never locked";
  ASSERT_GT(resumed, first_none) << "contact pairs never came back";
  // Locked once the newest report is older than the maximum age: from the last report of the
  // stopped server (recorded; a run of late reports before the stop makes the aged run longer
  // than kMaxAge, as seen in CI, but not the lock later).
  // The recorder can lose the last reports (best effort, on a loaded machine: CI had it lock 7
  // states after the last recorded one), so the stopped server's own last answer counts too:
  // its log says which state it was.
  std::uint64_t last_report = 0;
  for (const auto& [seq, p] : rec.pairs())
    if (seq < first_none) last_report = std::max(last_report, seq);
  std::smatch last_answered;
  const std::string server_log = sys.log("collision_server_1");
  if (std::regex_search(server_log, last_answered,
                        std::regex(R"(stopped after \d+ queries \(the last of state (\d+)\))")))
    last_report = std::max<std::uint64_t>(last_report, std::stoull(last_answered[1].str()));
  else
    ADD_FAILURE() << "the first collision server did not log its last answer: " << server_log;
  ASSERT_GT(last_report, 0u) << "no report of the first collision server recorded";
  EXPECT_LE(first_none - last_report, static_cast<std::uint64_t>(kMaxAge) + 1)
      << "locked later than the maximum contact age after the last report (state " << last_report
      << ")";
  int locked = 0, fresh_after = 0;
  for (const auto& [seq, c] : commands) {
    if (seq >= first_none && seq < resumed) {
      EXPECT_EQ(c.contacts(), 2) << "state " << seq
                                 << ": lower tasks unlocked without usable contact pairs";
      ++locked;
    }
    fresh_after += seq > resumed && c.contacts() == 0;
  }
  EXPECT_GT(locked, 100);
  EXPECT_GT(fresh_after, 100)
      << "the controller did not return to fresh contact pairs after recovery";
  std::printf(
      "contact pairs aged from state %lu, locked from %lu (max age %d), back from %lu: %d locked, "
      "%d fresh after\n",
      static_cast<unsigned long>(first_aged), static_cast<unsigned long>(first_none), kMaxAge,
      static_cast<unsigned long>(resumed), locked, fresh_after);
}

TEST(Pipeline, UdpRobotBridgeFollowsTheSameTrajectoryAsSimBridge) {
  std::map<std::uint64_t, msg::JointState> sim_states, udp_states;
  {
    System sys(215);
    Recorder rec(sys.domain());
    sys.start("collision_server", {"--robot", "justin19"});
    sys.start("controller",
              {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene, "--lockstep"});
    const auto bridge = sys.start(
        "sim_bridge", {"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(),
                       "--lockstep", "--steps", std::to_string(kSteps), "--wait-subscribers", "3"});
    ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(240)));
    rec.settleAfterLockstep(kSteps);
    sim_states = rec.states();
  }
  {
    System sys(216);
    Recorder rec(sys.domain());
    // A free UDP port on loopback for the bridge.
    const int port = 20000 + static_cast<int>(::getpid() % 20000);
    sys.start("collision_server", {"--robot", "justin19"});
    sys.start("controller",
              {"--robot", source("config/robots/justin19.urdf"), "--scene", kScene, "--lockstep"});
    const auto bridge = sys.start(
        "robot_bridge", {"--robot", source("config/robots/justin19.urdf"), "--udp-port",
                         std::to_string(port), "--lockstep", "--steps", std::to_string(kSteps),
                         "--wait-subscribers", "3", "--udp-timeout", "5"});
    sys.startPlain("udp_sim_peer",
                   {"--robot", source("config/robots/justin19.urdf"), "--bridge-address",
                    "127.0.0.1:" + std::to_string(port), "--q0", homePosture(), "--lockstep"});
    ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(240)));
    rec.settleAfterLockstep(kSteps);
    udp_states = rec.states();
  }
  // Both runs are lockstep, so both bridges sent every state; the recorder's best-effort
  // reader may still lose one on a loaded machine. States seen in both runs are compared, and
  // nearly all must have been seen, the last one included.
  double worst = 0;
  int compared = 0;
  for (int k = 0; k < kSteps; ++k) {
    if (!sim_states.count(k) || !udp_states.count(k)) continue;
    ++compared;
    for (int j = 0; j < 19; ++j)
      worst = std::max(worst, std::abs(sim_states[k].q()[static_cast<std::size_t>(j)] -
                                       udp_states[k].q()[static_cast<std::size_t>(j)]));
  }
  ASSERT_GE(compared, kSteps * 95 / 100) << "the recorder saw too few states of the two runs";
  ASSERT_TRUE(sim_states.count(kSteps - 1) && udp_states.count(kSteps - 1));
  EXPECT_LE(worst, 1e-9) << "the UDP robot drifted from the simulator bridge";
  double moved = 0;
  for (int j = 0; j < 19; ++j)
    moved = std::max(moved, std::abs(sim_states[kSteps - 1].q()[static_cast<std::size_t>(j)] -
                                     sim_states[0].q()[static_cast<std::size_t>(j)]));
  EXPECT_GT(moved, 1e-3) << "the robot did not move: the comparison would be empty";
  std::printf(
      "UDP robot vs sim_bridge over %d of %d states: largest joint difference %.2e rad (robot "
      "moved %.3f rad)\n",
      compared, kSteps, worst, moved);
}

}  // namespace
}  // namespace tauguard::test

// Faults in real time (issue 7): kill -9 each process in turn during a real-time run and start
// it again. No other process crashes, no NaN reaches a torque, the applied torque never changes
// faster than the rate limit, every outage shows in the monitor, and control recovers after
// each restart (after a bridge restart, with the new bridge session's contact pairs).
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>

#include "robot_bridge/bridge_core.hpp"
#include "apps/launch/system_recorder.hpp"
#include "tests/apps/system/system_harness.hpp"

namespace {

using namespace tauguard;
using namespace tauguard::test;
using namespace std::chrono_literals;

const std::string kUrdf = source("config/robots/justin19.urdf");
const std::string kScene = source("tests/apps/system/data/reach.yaml");
constexpr auto kOutage = 4s;  // longer than the monitor's 2.5 s "silent" threshold
constexpr auto kRecover = std::chrono::milliseconds(180000);

/// The monitor's JSON lines so far (its log also holds spdlog lines; those are skipped).
std::vector<YAML::Node> monitorLines(const std::string& log) {
  std::vector<YAML::Node> lines;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line.front() == '{' && line.back() == '}') {
      try {
        lines.push_back(YAML::Load(line));
      } catch (const YAML::Exception&) {
      }
    }
  return lines;
}

YAML::Node processEntry(const YAML::Node& line, const std::string& process) {
  for (const auto& p : line["processes"])
    if (p["process"].as<std::string>() == process) return p;
  return YAML::Node();
}

bool silent(const YAML::Node& line, const std::string& process) {
  const YAML::Node p = processEntry(line, process);
  return p.IsMap() && p["silent"].as<bool>();
}

TEST(Faults, KillNineEachProcessInTurnAndRestart) {
  System sys(225);
  const bridge::BridgeConfig cfg = bridge::loadBridgeConfig(source("config/bridge.yaml"));
  tauguard::dds::DdsOptions o;
  o.domain_id = sys.domain();
  o.profiles_file = source("config/dds_profiles.xml");
  tauguard::dds::Participant participant(o, "test_recorder");
  node::RecordedStreams streams;
  streams.controller_status = true;
  node::SystemRecorder rec(participant, 19, streams);

  const std::vector<std::string> cs_args = {"--robot", "justin19"};
  const std::vector<std::string> ctrl_args = {"--robot", kUrdf, "--scene", kScene};
  const std::vector<std::string> bridge_args = {
      "--robot", kUrdf, "--q0", homePosture(), "--wait-subscribers", "4", "--steps", "100000000"};
  std::map<std::string, std::size_t> index;
  std::map<std::string, int> starts;
  auto start = [&](const std::string& name, const std::vector<std::string>& args) {
    std::string log = name;
    log.append("_").append(std::to_string(++starts[name]));
    index[name] = sys.start(name, args, log);
  };
  start("collision_server", cs_args);
  start("controller", ctrl_args);
  start("monitor", {"--json"});
  start("sim_bridge", bridge_args);

  // Under control: commands that used contact pairs (contacts 0, of this state, or 1, an older
  // report within the maximum age, re-evaluated at the state). In real time the controller
  // answers a state at once with the newest report, most often the previous state's (the
  // collision server answers the same state in parallel): "fresh only" never came in one run.
  auto usableCommands = [](const node::RecordedSession& s, std::uint64_t after) {
    long n = 0;
    for (auto it = s.commands.upper_bound(after); it != s.commands.end(); ++it)
      n += it->second.contacts() != 2;
    return n;
  };
  ASSERT_TRUE(rec.waitFor(
      [&](const auto& s) { return !s.empty() && usableCommands(s.back(), 0) > 1000; }, kRecover))
      << "the system never ran";

  auto othersRunning = [&](const std::string& victim) {
    for (const auto& [name, i] : index) {
      if (name != victim) {
        EXPECT_TRUE(sys.child(i).running()) << name << " stopped while " << victim << " was down";
      }
    }
  };
  std::map<std::string, std::pair<double, double>>
      outage_s;  // monitor_1's clock is not ours: kept as our own times
  const auto t0 = std::chrono::steady_clock::now();
  auto now_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  for (const std::string victim : {"controller", "collision_server", "sim_bridge"}) {
    const std::uint64_t seq_before = rec.newestState();
    const std::size_t sessions_before = rec.sessions().size();
    const double down = now_s();
    EXPECT_EQ(sys.stop(index[victim], SIGKILL), 128 + SIGKILL);
    std::this_thread::sleep_for(kOutage);  // the outage itself, not a wait for an event
    othersRunning(victim);
    start(victim, victim == "controller"         ? ctrl_args
                  : victim == "collision_server" ? cs_args
                                                 : bridge_args);
    outage_s[victim] = {down, now_s()};
    // Recovered: 500 commands with contact pairs after the restart (in a new session for the
    // bridge).
    const bool recovered = rec.waitFor(
        [&](const auto& s) {
          if (s.empty()) return false;
          if (victim == "sim_bridge")
            return s.size() > sessions_before && usableCommands(s.back(), 0) > 500;
          return usableCommands(s.back(), seq_before + 1) > 500;
        },
        kRecover);
    EXPECT_TRUE(recovered) << "no control with contact pairs after restarting " << victim;
    std::printf("%s killed at %.1f s, restarted at %.1f s, control recovered at %.1f s\n",
                victim.c_str(), down, outage_s[victim].second, now_s());
  }

  // Each restarted process's new writer was accepted as the legitimate one (its predecessor,
  // killed, went silent; services/dds/writer_pin.hpp): no sample of any writer was dropped as an
  // intruder's, no stream was ever ambiguous, and the survivors logged the new writer.
  for (const auto& r : rec.reportHistory()) {
    EXPECT_EQ(r.intruder_samples(), 0u)
        << r.process().data() << " dropped a restarted process's samples as an intruder's ("
        << r.intruder_topic().data() << " from '" << r.intruder_participant().data() << "')";
    EXPECT_NE(r.writer_pin(), 2) << r.process().data() << ": a stream was ambiguous";
  }
  auto acceptedWriters = [&](const std::string& log, const std::string& stream) {
    std::ifstream in(sys.path(log));
    std::set<std::string> guids;
    const std::string key = stream + ": accepting writer ";
    for (std::string line; std::getline(in, line);)
      if (const auto p = line.find(key); p != std::string::npos)
        guids.insert(line.substr(p + key.size(), 33));
    return guids.size();
  };
  // The survivors log the writer they accept with their 1 Hz report: control may have
  // recovered before that line is written, so each is waited for (60 s at most).
  auto acceptedEventually = [&](const std::string& log, const std::string& stream) {
    std::size_t n = acceptedWriters(log, stream);
    for (int i = 0; i < 120 && n < 2; ++i) {
      std::this_thread::sleep_for(500ms);
      n = acceptedWriters(log, stream);
    }
    return n;
  };
  EXPECT_EQ(acceptedEventually("sim_bridge_1.log", "torque_command"), 2u)
      << "the bridge did not accept the restarted controller's writer";
  EXPECT_EQ(acceptedEventually("controller_2.log", "contact_pairs"), 2u)
      << "the controller did not accept the restarted collision server's writer";
  EXPECT_EQ(acceptedEventually("controller_2.log", "joint_state"), 2u)
      << "the controller did not accept the restarted bridge's writer";

  // The first monitor has shown the bridge's restart before it is killed in turn.
  auto monitorCountedRestart = [&] {
    for (const auto& line : monitorLines(sys.path("monitor_1.log")))
      if (line["restarts"]["joint_state"].as<long>() >= 1) return true;
    return false;
  };
  for (int i = 0; i < 60 && !monitorCountedRestart(); ++i) std::this_thread::sleep_for(500ms);

  // The monitor itself: killed, restarted, and it sees every process again.
  EXPECT_EQ(sys.stop(index["monitor"], SIGKILL), 128 + SIGKILL);
  std::this_thread::sleep_for(1s);
  othersRunning("monitor");
  start("monitor", {"--json"});
  const std::string monitor2 = sys.path("monitor_2.log");
  bool sees_all = false;
  for (int i = 0; i < 120 && !sees_all; ++i) {
    std::this_thread::sleep_for(1s);
    for (const auto& line : monitorLines(monitor2)) {
      bool all = true;
      for (const char* p : {"sim_bridge", "collision_server", "controller"})
        all = all && processEntry(line, p).IsMap() && !silent(line, p);
      sees_all = sees_all || (all && line["rates"]["torque_command"].as<double>() > 100);
    }
  }
  EXPECT_TRUE(sees_all) << "the restarted monitor does not see the running system";

  // Clean shutdown of everything still running.
  for (const char* name : {"sim_bridge", "controller", "collision_server", "monitor"})
    EXPECT_EQ(sys.stop(index[name], SIGINT), 0) << name;

  // No NaN (nor any non-system sample) on the torque and state streams.
  EXPECT_EQ(rec.rejectedCommands(), 0u);
  EXPECT_EQ(rec.rejectedStates(), 0u);

  // The applied torque (tau_measured) never changes faster than the rate limit, in any session.
  const double max_step = cfg.torque_rate_limit * cfg.period + 1e-9;
  double worst = 0;
  const auto sessions = rec.sessions();
  int bridge_sessions = 0;
  for (const auto& s : sessions) {
    if (s.states.empty()) continue;
    ++bridge_sessions;
    const msg::JointState* prev = nullptr;
    for (const auto& [seq, st] : s.states) {
      if (prev && seq == prev->header().seq() + 1 && seq >= 2)
        for (int k = 0; k < 19; ++k)
          worst = std::max(worst, std::abs(st.tau_measured()[static_cast<std::size_t>(k)] -
                                           prev->tau_measured()[static_cast<std::size_t>(k)]));
      prev = &st;
    }
  }
  EXPECT_EQ(bridge_sessions, 2) << "one bridge session before the bridge's kill, one after";
  EXPECT_LE(worst, max_step);

  // Every outage shows in the (first) monitor, which ran through all three.
  const auto lines = monitorLines(sys.path("monitor_1.log"));
  bool ctrl_silent_safe = false, cs_silent_unlocked = false, bridge_silent = false,
       bridge_restart = false;
  for (const auto& line : lines) {
    ctrl_silent_safe = ctrl_silent_safe || (silent(line, "controller") &&
                                            line["bridge_mode"].as<std::string>() == "SAFE");
    cs_silent_unlocked =
        cs_silent_unlocked || (silent(line, "collision_server") && line["controller"].IsMap() &&
                               line["controller"]["contacts"].as<std::string>() == "none");
    bridge_silent = bridge_silent || silent(line, "sim_bridge");
    bridge_restart = bridge_restart || line["restarts"]["joint_state"].as<long>() >= 1;
  }
  EXPECT_TRUE(ctrl_silent_safe)
      << "the monitor never showed the controller silent with the bridge in safe torque";
  EXPECT_TRUE(cs_silent_unlocked) << "the monitor never showed the collision server silent with "
                                     "the controller's contacts 'none'";
  EXPECT_TRUE(bridge_silent) << "the monitor never showed the bridge silent";
  EXPECT_TRUE(bridge_restart) << "the monitor never counted the bridge's restart";
  std::printf(
      "%zu monitor lines; largest applied-torque step %.4f Nm (limit %.4f); %zu recorded "
      "sessions\n",
      lines.size(), worst, max_step, sessions.size());
}

}  // namespace

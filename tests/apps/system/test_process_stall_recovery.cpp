// The processes' own recovery from a discovery that never completes (issue 13 §4, Fast DDS 2.9's
// stalled handshake, docs/security.md): the real executables on DDS domains 120 and 122 (121 is
// left empty: a participant there never matches anything, which is what a stalled handshake
// looks like from the waiting side).
// - The launcher's discovery wait (apps/launch/launcher.hpp, runSystem with a
//   dds::Recreatable recorder) recreates the recorder whose peers do not match, and the run
//   completes with every state recorded.
// - sim_bridge --wait-subscribers recreates its participant when its readers do not match within
//   --stall-bound, and the new participant's states reach a reader that joins afterwards.
// - tauguard_monitor --expect recreates its participant while an expected process has not
//   reported to it, and stops once it has; its --ready-file is written only then (domain 172);
//   with --expect-sources the same for an obstacle source (domain 175).
// - tauguard obstacles --wait-readers recreates its participant until its readers match, and
//   writes its --ready-file only then (domain 176).
// - tauguard_collision_server --wait-subscribers the same for its contact_pairs readers, and
//   answers no state before (domain 177).
// - A stall nobody recovers shows: the controller answering states with no collision server's
//   contact_pairs writer says so in its log and latency_report, and the monitor raises an ALERT
//   until the writer matches (domain 178).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "system_harness.hpp"

namespace tauguard::test {
namespace {

const std::string kJustin = source("config/robots/justin19.urdf");

/// Polls every 100 ms until \p done() holds, \p until passes or process \p p exits.
template <typename Process, typename Done>
void waitUntil(System& sys, const Process& p, std::chrono::steady_clock::time_point until,
               Done done) {
  while (!done() && std::chrono::steady_clock::now() < until &&
         !sys.launcher().waitExit(p, std::chrono::milliseconds(100))) {
  }
}

std::string readLog(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ProcessStallRecovery, TheLaunchersDiscoveryWaitRecreatesARecorderThatMatchesNothing) {
  System sys(120);
  // The first recorder participant is on an empty domain: its peers never match (a stall seen
  // from the recorder). The second is on the run's domain.
  int made = 0;
  dds::Recreatable<launch::RecorderParts> recorder(
      "test recorder",
      [&](int attempt) {
        ++made;
        dds::DdsOptions o = Recorder::options(attempt == 1 ? 121 : sys.domain());
        return std::make_unique<launch::RecorderParts>(o, "test_recorder", 19);
      },
      dds::StallPolicy{std::chrono::seconds(5), 30});
  launch::RunPlan plan;
  plan.services = {launch::service("collision_server", {"--robot", "justin19"})};
  // The bridge waits for the collision server's and the recorder's joint_state readers.
  plan.driver = launch::service("sim_bridge", {"--robot", kJustin, "--q0", homePosture(),
                                               "--wait-subscribers", "2", "--steps", "100"});
  plan.discovery_timeout = std::chrono::seconds(240);
  plan.max_wall_s = 240;
  plan.last_state = 99;
  const launch::RunOutcome out = launch::runSystem(sys.launcher(), recorder, plan);
  ASSERT_TRUE(out.ok()) << out.describe();
  EXPECT_GE(recorder.recreations(), 1) << "the recorder on the empty domain was not recreated";
  EXPECT_EQ(made, recorder.recreations() + 1);
  const auto states = recorder.get().recorder.states();
  // The run's states reach the recreated recorder (best effort: at least half, as elsewhere).
  EXPECT_GE(states.size(), 50u);
}

TEST(ProcessStallRecovery, TheBridgeRecreatesItsParticipantUntilItsReadersMatch) {
  System sys(122);
  const auto bridge =
      sys.start("sim_bridge", {"--robot", kJustin, "--q0", homePosture(), "--wait-subscribers", "1",
                               "--stall-bound", "5", "--steps", "200"});
  // Nobody reads joint_state yet: the bridge recreates its participant every 5 s. The
  // reader joins once the log says so (a 120 s bound: a loaded machine).
  const std::string log = sys.path("sim_bridge.log");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  waitUntil(sys, bridge, until,
            [&] { return readLog(log).find("participant recreated") != std::string::npos; });
  ASSERT_NE(readLog(log).find("participant recreated"), std::string::npos) << readLog(log);
  Recorder rec(sys.domain());
  ASSERT_TRUE(rec.waitForState(199, std::chrono::seconds(240)))
      << "the recreated bridge's states did not reach the reader that joined";
  ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(60)));
  EXPECT_EQ(sys.child(bridge).exit_code, 0) << readLog(log);
  const std::string text = readLog(log);
  EXPECT_NE(text.find("joint_state readers matched after"), std::string::npos) << text;
  // One bridge session, begun after the match (joint_state is best effort: a loaded machine
  // loses some, as in the other multi-process tests at least half arrive).
  EXPECT_EQ(rec.recorder().sessions().size(), 1u);
  EXPECT_GE(rec.states().size(), 100u);
}

TEST(ProcessStallRecovery, TheMonitorRecreatesItsParticipantUntilTheExpectedProcessesReport) {
  // tauguard_monitor --expect: a process that has not reported to its participant within the
  // stall bound (here: the collision server, not started yet) makes it recreate the participant
  // and its readers; once the process reports, nothing more is recreated, and the monitor
  // writes its --ready-file (what tauguard demo waits for before it starts the bridge). Domain
  // 172.
  System sys(172);
  const std::string ready = sys.path("monitor.ready");
  const auto monitor = sys.start("monitor", {"--json", "--expect", "collision_server",
                                             "--stall-bound", "3", "--ready-file", ready});
  const std::string log = sys.path("monitor.log");
  auto count = [&](const std::string& what) {
    const std::string text = readLog(log);
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
      ++n;
    return n;
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  waitUntil(sys, monitor, until, [&] { return count("participant recreated") > 0; });
  ASSERT_GE(count("participant recreated"), 1u) << readLog(log);
  EXPECT_FALSE(std::filesystem::exists(ready)) << "ready before the collision server ran";
  EXPECT_NE(readLog(log).find("latency_report of collision_server not matched within"),
            std::string::npos)
      << readLog(log);
  sys.start("collision_server", {"--robot", "justin19"});
  const std::string seen = "\"process\":\"collision_server\"";
  waitUntil(sys, monitor, until, [&] { return count(seen) > 0; });
  ASSERT_GE(count(seen), 1u) << "the monitor never showed the collision server\n" << readLog(log);
  // Ready once its contact_pairs copy matched too (the same handshake: moments later).
  waitUntil(sys, monitor, until, [&] { return std::filesystem::exists(ready); });
  EXPECT_EQ(readLog(ready), "collision_server\n") << readLog(log);
  EXPECT_NE(readLog(log).find("ready: collision_server seen after"), std::string::npos)
      << readLog(log);
  // Reported: two more stall bounds pass without another participant.
  const std::size_t recreated = count("participant recreated");
  const std::size_t lines = count(seen);
  waitUntil(sys, monitor, until, [&] { return count(seen) >= lines + 7; });
  EXPECT_GE(count(seen), lines + 7) << "the monitor stopped printing";
  EXPECT_EQ(count("participant recreated"), recreated) << readLog(log);
}

TEST(ProcessStallRecovery, TheMonitorRecreatesItsParticipantUntilItHearsTheObstacleSource) {
  // tauguard_monitor --expect-sources 1: while its obstacles reader has matched no writer (here:
  // no source runs yet) the participant is recreated every stall bound and no --ready-file is
  // written; once a source runs, the file names it. tauguard demo waits for that file: once,
  // under load, the demo's monitor never heard the source (a stalled handshake). Domain 175.
  System sys(175);
  const std::string ready = sys.path("monitor.ready");
  const auto monitor = sys.start(
      "monitor", {"--json", "--expect-sources", "1", "--stall-bound", "3", "--ready-file", ready});
  const std::string log = sys.path("monitor.log");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  waitUntil(sys, monitor, until,
            [&] { return readLog(log).find("participant recreated") != std::string::npos; });
  ASSERT_NE(readLog(log).find("participant recreated"), std::string::npos) << readLog(log);
  EXPECT_NE(readLog(log).find("obstacles of 1 source(s) not matched within"), std::string::npos)
      << readLog(log);
  EXPECT_FALSE(std::filesystem::exists(ready)) << "ready before any obstacle source ran";
  const auto obstacles =
      sys.start("obstacles", {"--scene", source("config/scenes/obstacle.obstacles.yaml")});
  waitUntil(sys, monitor, until, [&] { return std::filesystem::exists(ready); });
  EXPECT_EQ(readLog(ready), "obstacle sources 1\n") << readLog(log);
  EXPECT_NE(readLog(log).find("ready: 1 obstacle source(s) seen after"), std::string::npos)
      << readLog(log);
  (void)obstacles;
}

TEST(ProcessStallRecovery, TheObstacleSourceRecreatesItsParticipantUntilItsReadersMatch) {
  // tauguard obstacles --wait-readers 1: while no `obstacles` reader has matched (here: none
  // runs yet) the participant is recreated every stall bound and no --ready-file is written;
  // once a reader runs (a monitor), the file. tauguard demo waits for that file: once, under
  // load, the demo's collision server never heard the source (a stalled handshake). Domain 176.
  System sys(176);
  const std::string ready = sys.path("obstacles.ready");
  const auto obstacles =
      sys.start("obstacles", {"--scene", source("config/scenes/obstacle.obstacles.yaml"),
                              "--wait-readers", "1", "--stall-bound", "3", "--ready-file", ready});
  const std::string log = sys.path("obstacles.log");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  waitUntil(sys, obstacles, until,
            [&] { return readLog(log).find("participant recreated") != std::string::npos; });
  ASSERT_NE(readLog(log).find("participant recreated"), std::string::npos) << readLog(log);
  EXPECT_NE(readLog(log).find("1 obstacles reader(s) not matched within"), std::string::npos)
      << readLog(log);
  EXPECT_FALSE(std::filesystem::exists(ready)) << "ready before any reader ran";
  const auto monitor = sys.start("monitor", {"--json"});
  waitUntil(sys, obstacles, until, [&] { return std::filesystem::exists(ready); });
  EXPECT_EQ(readLog(ready), "obstacles readers 1\n") << readLog(log);
  EXPECT_NE(readLog(log).find("ready: 1 obstacles reader(s) matched"), std::string::npos)
      << readLog(log);
  (void)monitor;
}

TEST(ProcessStallRecovery, TheCollisionServerRecreatesItsParticipantUntilItsReadersMatch) {
  // tauguard_collision_server --wait-subscribers 1: while no contact_pairs reader has matched
  // (here: none runs yet) the participant is recreated every stall bound, no --ready-file is
  // written and no state is answered (its joint_state reader joins after the wait); once a reader
  // runs (a monitor, an observer of the copy), the file. tauguard demo waits for it: once, under
  // load, the demo's controller never matched the server's contact_pairs (a stalled handshake).
  // Domain 177.
  System sys(177);
  const std::string ready = sys.path("collision_server.ready");
  const auto server =
      sys.start("collision_server", {"--robot", "justin19", "--wait-subscribers", "1",
                                     "--stall-bound", "3", "--ready-file", ready});
  const std::string log = sys.path("collision_server.log");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  waitUntil(sys, server, until,
            [&] { return readLog(log).find("participant recreated") != std::string::npos; });
  ASSERT_NE(readLog(log).find("participant recreated"), std::string::npos) << readLog(log);
  EXPECT_NE(readLog(log).find("1 contact_pairs reader(s) not matched within"), std::string::npos)
      << readLog(log);
  EXPECT_NE(readLog(log).find("matched so far: 0 of 1 contact_pairs reader(s)"), std::string::npos)
      << readLog(log);
  EXPECT_FALSE(std::filesystem::exists(ready)) << "ready before any reader ran";
  const auto monitor = sys.start("monitor", {"--json"});
  waitUntil(sys, server, until, [&] { return std::filesystem::exists(ready); });
  EXPECT_EQ(readLog(ready), "contact_pairs readers 1\n") << readLog(log);
  EXPECT_NE(readLog(log).find("ready: 1 contact_pairs reader(s) matched"), std::string::npos)
      << readLog(log);
  (void)monitor;
}

/// The newest line of the monitor's JSON log that has a "processes" entry for \p process.
std::string newestMonitorLine(const std::string& log, const std::string& process) {
  std::istringstream in(readLog(log));
  std::string newest;
  const std::string key = "{\"process\":\"" + process + "\"";
  for (std::string line; std::getline(in, line);)
    if (line.find(key) != std::string::npos) newest = line;
  return newest;
}

TEST(ProcessStallRecovery, AControllerAnsweringWithoutContactPairsRaisesAnAlertUntilTheyMatch) {
  // What a stalled handshake between the controller and the collision server looks like in a
  // deployment (once, under load, the demo's controller never matched the server): the
  // controller answers every state, its lower tasks locked ("no usable contact pairs"). Here no
  // collision server runs at first: the controller's log has an ALERT, its latency_report names
  // contact_pairs, and the monitor shows an ALERT; once a server runs, the alert clears.
  System sys(178);
  sys.start("controller", {"--robot", kJustin});
  sys.start("monitor", {"--json"});
  const auto bridge =
      sys.start("sim_bridge", {"--robot", kJustin, "--q0", homePosture(), "--steps", "300000"});
  const std::string monitor_log = sys.path("monitor.log"),
                    controller_log = sys.path("controller.log");
  const std::string alert = "controller answers states with no legitimate writer of contact_pairs";
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  waitUntil(sys, bridge, until, [&] {
    return newestMonitorLine(monitor_log, "controller").find(alert) != std::string::npos;
  });
  const std::string without = newestMonitorLine(monitor_log, "controller");
  ASSERT_NE(without.find(alert), std::string::npos) << readLog(monitor_log);
  EXPECT_NE(without.find("\"stream_without_writer\":\"contact_pairs\""), std::string::npos)
      << without;
  EXPECT_NE(readLog(controller_log).find("with no legitimate writer of contact_pairs matched"),
            std::string::npos)
      << readLog(controller_log);
  // The bridge's own pinned stream (torque_command) has its writer: no alert names it.
  EXPECT_EQ(without.find("sim_bridge answers states"), std::string::npos) << without;

  sys.start("collision_server", {"--robot", "justin19"});
  waitUntil(sys, bridge, until, [&] {
    const std::string line = newestMonitorLine(monitor_log, "controller");
    return line.find("\"stream_without_writer\":\"\"") != std::string::npos &&
           line.find(alert) == std::string::npos;
  });
  const std::string with = newestMonitorLine(monitor_log, "controller");
  EXPECT_EQ(with.find(alert), std::string::npos) << with;
  EXPECT_NE(with.find("\"stream_without_writer\":\"\""), std::string::npos) << with;
  EXPECT_NE(readLog(controller_log).find("contact_pairs: accepting writer"), std::string::npos)
      << readLog(controller_log);
}

TEST(ProcessStallRecovery, TheCollisionServerRefusesBadWaitOptionsNamingThem) {
  const std::string out = ::testing::TempDir() + "collision_server_args.txt";
  auto run = [&](const std::string& args, int& rc) {
    const std::string cmd = std::string(TAUGUARD_BINARY_DIR) + "/tauguard_collision_server " +
                            args + " > " + out + " 2>&1";
    rc = WEXITSTATUS(std::system(cmd.c_str()));
    std::ifstream in(out);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  int rc = -1;
  const std::string help = run("--help", rc);
  EXPECT_EQ(rc, 0) << help;
  for (const char* option :
       {"--wait-subscribers N", "--wait-sources K", "--stall-bound S", "--ready-file FILE"})
    EXPECT_NE(help.find(option), std::string::npos) << option << " missing from\n" << help;
  for (const auto& [args, why] : std::vector<std::pair<std::string, std::string>>{
           {"--wait-subscribers x", "--wait-subscribers"},
           {"--wait-subscribers -1", "--wait-subscribers must be a whole number >= 0"},
           {"--wait-subscribers 1001", "--wait-subscribers must be in [0, 1000]"},
           {"--wait-sources 1.5", "--wait-sources must be a whole number"},
           {"--stall-bound 0", "--stall-bound must be in (0, 3600] s"},
           {"--ready-file r.txt", "--ready-file needs --wait-subscribers or --wait-sources"}}) {
    const std::string text = run(args, rc);
    EXPECT_EQ(rc, 2) << args << ": " << text;
    EXPECT_NE(text.find(why), std::string::npos) << args << ": " << text;
  }
  std::remove(out.c_str());
}

}  // namespace
}  // namespace tauguard::test

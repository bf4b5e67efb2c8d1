// DDS Security (docs/security.md) with the real processes: credentials from
// scripts/make_security.sh in a temporary folder (never in the tree), Fast DDS 2.9's builtin
// plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC). Domains 201-206 are this file's (Fast DDS
// domain ids end at 232: the UDP port of domain d is 7400 + 250 d).
// Nothing here sleeps for timing: every "never" is checked after an event that proves the
// opportunity was there (a secured reader received thousands of states meanwhile; the
// bridge published latency reports covering the whole attempt).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <regex>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "collision_server/distance_query.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "tests/apps/system/library_check.hpp"
#include "services/dds/stall_recovery.hpp"
#include "services/dds/writer_pin.hpp"
#include "tests/apps/system/system_harness.hpp"

namespace tauguard::test {
namespace {

namespace fs = std::filesystem;
using JointStateReader = dds::Reader<msg::JointState, msg::JointStatePubSubType>;
using JointStateWriter = dds::Writer<msg::JointState, msg::JointStatePubSubType>;
using CommandWriter = dds::Writer<msg::TorqueCommand, msg::TorqueCommandPubSubType>;
using CommandReader = dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType>;

constexpr int kSteps = 300;
const std::string kScene = source("tests/apps/system/data/reach.yaml");
constexpr auto kDiscovery =
    std::chrono::seconds(120);  // security handshakes on a loaded 2-core machine

class Security : public ::testing::Test {
 protected:
  /// One set of credentials for the whole suite (the script takes seconds).
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tauguard-security-" + std::to_string(::getpid()));
    const std::string log = dir_.string() + ".log";
    const std::string cmd = source("scripts/make_security.sh") + " --with-test-identities " +
                            dir_.string() + " >" + log + " 2>&1";
    const int rc = std::system(cmd.c_str());
    generated_ = rc == 0;
    if (!generated_) {
      std::ifstream in(log);
      std::cerr << "make_security.sh failed (" << rc << "):\n" << in.rdbuf() << "\n";
    }
    std::error_code ec;
    fs::remove(log, ec);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  void SetUp() override {
    ASSERT_TRUE(generated_) << "no credentials: scripts/make_security.sh failed";
  }

  static std::string dir() { return dir_.string(); }
  /// DDS options of a secured participant of this test process with \p identity.
  static dds::DdsOptions secured(int domain, const std::string& identity) {
    dds::DdsOptions o = Recorder::options(domain);
    o.security_dir = dir();
    o.security_identity = identity;
    return o;
  }
  /// Process arguments plus the credentials.
  static std::vector<std::string> withSecurity(std::vector<std::string> args) {
    args.insert(args.end(), {"--security", dir()});
    return args;
  }
  /// A secured sim_bridge in real time, no controller: the robot in safe torque.
  static std::size_t startBridgeAlone(System& sys) {
    return sys.start("sim_bridge", withSecurity({"--robot", source("config/robots/justin19.urdf"),
                                                 "--q0", homePosture()}));
  }

  /// The secured lockstep pipeline run to its end: collision server and controller, then
  /// \p before_bridge (an intruder joins there), then the bridge once the recorder has matched
  /// the services' writers (the handshakes done, so it misses none of their samples); every
  /// state answered, every command the in-process libraries' (library_check.hpp).
  static void runSecuredLockstep(System& sys, Recorder& rec, const std::string& label,
                                 const std::function<void()>& before_bridge = {}) {
    sys.start("collision_server", withSecurity({"--robot", "justin19"}));
    sys.start("controller", withSecurity({"--robot", source("config/robots/justin19.urdf"),
                                          "--scene", kScene, "--lockstep", "--status-every", "50"}));
    if (before_bridge) before_bridge();
    ASSERT_TRUE(rec.waitForPairsAndCommandWriters(kDiscovery))
        << "the recorder never matched the collision server's and controller's writers";
    const auto bridge = sys.start(
        "sim_bridge",
        withSecurity({"--robot", source("config/robots/justin19.urdf"), "--q0", homePosture(),
                      "--lockstep", "--steps", std::to_string(kSteps), "--wait-subscribers", "3"}));
    // The bridge waits for its three subscribers, the recorder among them: a stalled recorder
    // handshake is recovered here, before the bridge's first state.
    ASSERT_TRUE(rec.waitForBridge(kDiscovery)) << "the recorder never matched the secured bridge";
    ASSERT_TRUE(sys.waitExit(bridge, std::chrono::seconds(300)))
        << "the secured lockstep run did not finish";
    EXPECT_EQ(sys.child(bridge).exit_code, 0);
    expectEveryStateAnswered(rec.recorder(), kSteps, std::chrono::seconds(30));
    EXPECT_TRUE(rec.waitForState(kSteps - 1, std::chrono::seconds(30)));
    EXPECT_TRUE(rec.waitForCommands(
        [](const auto& c) { return !c.empty() && c.rbegin()->first >= kSteps - 1; },
        std::chrono::seconds(30)));
    expectPipelineMatchesLibraries(rec.recorder(), kSteps, kScene, label);
  }

  static fs::path dir_;
  static bool generated_;
};
fs::path Security::dir_;
bool Security::generated_ = false;

/// A command the bridge would apply: the right size, finite, answering (echoing the header
/// of) \p state.
msg::TorqueCommand forgedCommand(const msg::JointState& state) {
  msg::TorqueCommand tc;
  tc.header(state.header());
  tc.n(19);
  for (std::size_t k = 0; k < 19; ++k) tc.tau()[k] = 2.0;
  return tc;
}

/// A participant of this process with the controller's identity, reading states and writing
/// commands (recreated by dds::Recreatable when its handshake with the bridge stalls).
struct ControllerParts {
  // Named as the launcher names the controller: the bridge accepts torque_command only from a
  // participant of that name (docs/dds.md).
  explicit ControllerParts(const dds::DdsOptions& o)
      : participant(o, "controller"),
        states(participant, "joint_state"),
        commands(participant, "torque_command") {}
  dds::Participant participant;
  JointStateReader states;
  CommandWriter commands;
};

/// The intruder: a valid identity that may read joint_state only.
struct IntruderParts {
  explicit IntruderParts(const dds::DdsOptions& o)
      : participant(o, "intruder"), states(participant, "joint_state") {}
  dds::Participant participant;
  JointStateReader states;
};

/// How many recorded states do not report safe torque.
int statesNotSafe(Recorder& rec) {
  int n = 0;
  for (const auto& [seq, s] : rec.states())
    n += s.bridge_mode() != static_cast<int>(bridge::BridgeMode::Safe);
  return n;
}

TEST_F(Security, WithoutCredentialsNothingIsReadNorApplied) {
  System sys(201);
  // The participant without credentials exists first, so it has every chance to discover.
  dds::Participant plain(Recorder::options(sys.domain()), "plain_intruder");
  JointStateReader plain_states(plain, "joint_state");
  CommandWriter plain_commands(plain, "torque_command");
  startBridgeAlone(sys);
  Recorder rec(secured(sys.domain(), "monitor"));  // the secured yardstick: it does discover
  ASSERT_TRUE(rec.waitForBridge(kDiscovery))
      << "the secured recorder never matched the secured bridge";
  // Gives the attacker the states it cannot read itself (its best chance): the recorder's identity.
  JointStateReader spy(rec.participant(), "joint_state");
  ASSERT_TRUE(spy.waitForMatched(1, kDiscovery) && rec.waitForState(500, kDiscovery))
      << "the secured recorder received no states";
  const std::uint64_t flood_from = rec.newestState();
  // Forged commands for 3 s of the bridge's own clock (3000 states), each answering the
  // newest state, and every joint_state the participant without credentials might have
  // received taken.
  msg::JointState newest, js;
  long read = 0, written = 0;
  const auto flood_until = std::chrono::steady_clock::now() + kDiscovery;
  while (rec.newestState() < flood_from + 3000 && std::chrono::steady_clock::now() < flood_until) {
    if (spy.takeLatest(newest)) {
      plain_commands.write(forgedCommand(newest));
      ++written;
    }
    while (plain_states.take(js)) ++read;
    spy.waitForData(std::chrono::milliseconds(5));
  }
  ASSERT_GE(rec.newestState(), flood_from + 3000);
  // A report of the bridge that covers the whole flood.
  ASSERT_TRUE(rec.waitForReport(
      "sim_bridge", [&](const msg::LatencyReport& r) { return r.cycles() > flood_from + 3100; },
      kDiscovery));
  const msg::LatencyReport report = rec.reports().at("sim_bridge");
  EXPECT_EQ(plain_states.matched(), 0)
      << "a participant without credentials matched the bridge's joint_state";
  EXPECT_EQ(read, 0) << "a participant without credentials read joint_state";
  EXPECT_EQ(plain_commands.matched(), 0)
      << "the bridge matched a torque_command writer without credentials";
  EXPECT_EQ(report.samples_received(), 0u)
      << "the bridge received commands from a participant without credentials";
  EXPECT_EQ(report.samples_invalid(), 0u);
  EXPECT_EQ(statesNotSafe(rec), 0) << "the forged commands took the robot out of safe torque";
  EXPECT_GT(written, 1000);

  // Control: the same commands from a participant with the controller's identity, answering
  // the states it reads itself, take the robot out of safe torque: the checks above would
  // have seen an injection.
  dds::Recreatable<ControllerParts> controller("test controller", [&](int) {
    return std::make_unique<ControllerParts>(secured(sys.domain(), "controller"));
  });
  ASSERT_TRUE(controller.waitMatched(
      "the bridge's torque_command reader",
      [](ControllerParts& c, std::chrono::milliseconds wait) {
        return c.commands.waitForMatched(1, wait);
      },
      kDiscovery))
      << "the controller identity never matched the bridge";
  JointStateReader& controller_states = controller.get().states;
  CommandWriter& commands = controller.get().commands;
  bool left_safe = false;
  const auto until = std::chrono::steady_clock::now() + kDiscovery;
  while (!left_safe && std::chrono::steady_clock::now() < until) {
    controller_states.waitForData(std::chrono::milliseconds(100));
    while (controller_states.take(js)) {
      commands.write(forgedCommand(js));
      left_safe = left_safe || js.bridge_mode() != static_cast<int>(bridge::BridgeMode::Safe);
    }
  }
  EXPECT_TRUE(left_safe) << "the controller's identity could not command the bridge either: the "
                            "checks above prove nothing";
  std::printf(
      "without credentials: %ld forged commands over 3000 states: %d + %d matched, %ld states "
      "read, %lu commands received by the "
      "bridge; with the controller's identity the bridge %s safe torque\n",
      written, plain_states.matched(), plain_commands.matched(), read,
      static_cast<unsigned long>(report.samples_received()), left_safe ? "left" : "did not leave");
}

TEST_F(Security, ValidIdentityWithoutPublishPermissionIsRefused) {
  System sys(202);
  startBridgeAlone(sys);
  Recorder rec(secured(sys.domain(), "monitor"));
  // The yardstick first: the secured recorder reads the bridge's states and reports.
  ASSERT_TRUE(rec.waitForBridge(kDiscovery))
      << "the secured recorder never matched the secured bridge";
  // The intruder is authenticated and may read joint_state ...
  dds::Recreatable<IntruderParts> intruder_parts("intruder", [&](int) {
    return std::make_unique<IntruderParts>(secured(sys.domain(), "intruder"));
  });
  ASSERT_TRUE(intruder_parts.waitMatched(
      "the bridge's joint_state writer",
      [](IntruderParts& p, std::chrono::milliseconds wait) {
        return p.states.waitForMatched(1, wait);
      },
      kDiscovery))
      << "the intruder's permitted reader never matched: not a valid identity?";
  dds::Participant& intruder = intruder_parts.get().participant;
  JointStateReader& states = intruder_parts.get().states;
  // ... but Fast DDS's access control refuses its torque_command writer (and a joint_state
  // writer: it cannot impersonate the bridge either) when it is created, locally.
  std::string refusal;
  try {
    CommandWriter commands(intruder, "torque_command");
    ADD_FAILURE() << "the intruder created a torque_command writer (matched " << commands.matched()
                  << ")";
  } catch (const dds::DdsError& e) {
    refusal = e.what();
  }
  EXPECT_NE(refusal.find("torque_command"), std::string::npos) << refusal;
  EXPECT_THROW(JointStateWriter(intruder, "joint_state"), dds::DdsError);
  // Nor forge contact reports (-10 m, empty, future seq: issue 13), nor obstacles.
  EXPECT_THROW((dds::Writer<msg::ContactPairs, msg::ContactPairsPubSubType>(intruder,
                                                                            "contact_pairs")),
               dds::DdsError);
  EXPECT_THROW(
      (dds::Writer<msg::ObstacleSet, msg::ObstacleSetPubSubType>(intruder, "obstacles")),
      dds::DdsError);
  // A stolen permissions document does not help: the controller's names the controller's
  // subject, not the intruder's certificate, and the participant is refused at creation.
  const fs::path stolen = dir_.string() + "-stolen";
  fs::create_directories(stolen / "intruder");
  for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"})
    fs::copy_file(dir_ / f, stolen / f);
  fs::copy_file(dir_ / "intruder" / "cert.pem", stolen / "intruder" / "cert.pem");
  fs::copy_file(dir_ / "intruder" / "key.pem", stolen / "intruder" / "key.pem");
  fs::copy_file(dir_ / "controller" / "permissions.p7s", stolen / "intruder" / "permissions.p7s");
  dds::DdsOptions o = secured(sys.domain(), "intruder");
  o.security_dir = stolen.string();
  EXPECT_THROW(dds::Participant(o, "intruder_with_stolen_permissions"), dds::DdsError);
  std::error_code ec;
  fs::remove_all(stolen, ec);
  // The intruder reads what it may: 2000 states after the refusals.
  msg::JointState js;
  const auto until = std::chrono::steady_clock::now() + kDiscovery;
  while (states.received() < 2000 && std::chrono::steady_clock::now() < until) {
    states.waitForData(std::chrono::milliseconds(100));
    while (states.take(js)) {
    }
  }
  EXPECT_GE(states.received(), 2000u) << "the intruder's permitted reader received too little";
  // Nothing was applied: in a report covering all this the bridge received no command, and
  // the robot stayed in safe torque.
  const std::uint64_t upto = rec.newestState();
  ASSERT_TRUE(rec.waitForReport(
      "sim_bridge", [&](const msg::LatencyReport& r) { return r.cycles() > upto + 100; },
      kDiscovery));
  EXPECT_EQ(rec.reports().at("sim_bridge").samples_received(), 0u);
  EXPECT_EQ(statesNotSafe(rec), 0);
  std::printf(
      "intruder: joint_state reader matched and received %lu states; torque_command writer "
      "refused: %s\n",
      static_cast<unsigned long>(states.received()), refusal.c_str());
}

// --- The handshake stall (docs/security.md, Limits): detected and recovered ---------------
// The stall itself is a Fast DDS 2.9 race under CPU starvation (1 in 25 start-ups there) and
// cannot be provoked on purpose; what the recovery sees of it is a peer that should match and
// has not within the bound. The test's first participant gets exactly that: credentials of
// another set of CAs (a second scripts/make_security.sh run), so its handshake with the
// secured bridge never completes. The recovery recreates the participant (with the suite's
// credentials from the second attempt on), reports it, and the new one matches and reads.
TEST_F(Security, StalledHandshakeIsRecoveredByRecreatingTheParticipant) {
  const fs::path foreign = dir_.string() + "-foreign";
  ASSERT_EQ(
      std::system((source("scripts/make_security.sh") + " " + foreign.string() + " >/dev/null 2>&1")
                      .c_str()),
      0);
  System sys(205);
  startBridgeAlone(sys);
  std::vector<std::string> reports;
  std::vector<int> attempts;
  dds::Recreatable<IntruderParts> reader(
      "stalled reader",
      [&](int attempt) {
        attempts.push_back(attempt);
        dds::DdsOptions o = secured(sys.domain(), "monitor");
        if (attempt == 1) o.security_dir = foreign.string();  // its handshake never completes
        return std::make_unique<IntruderParts>(o);
      },
      dds::StallPolicy{std::chrono::seconds(20), 4},
      [&](const std::string& line) {
        std::printf("%s\n", line.c_str());
        reports.push_back(line);
      });
  const bool matched = reader.waitMatched(
      "the bridge's joint_state writer",
      [](IntruderParts& p, std::chrono::milliseconds wait) {
        return p.states.waitForMatched(1, wait);
      },
      std::chrono::seconds(20) + kDiscovery);
  std::error_code ec;
  fs::remove_all(foreign, ec);
  ASSERT_TRUE(matched) << "the recreated participant never matched the bridge either";
  EXPECT_GE(reader.recreations(), 1) << "the stalled first participant was not detected";
  ASSERT_GE(attempts.size(), 2u);
  ASSERT_FALSE(reports.empty());
  EXPECT_NE(reports.front().find("not matched within 20.0 s"), std::string::npos)
      << reports.front();
  EXPECT_NE(reports.front().find("participant recreated, attempt 2 of 4"), std::string::npos)
      << reports.front();
  // The recovered participant is a working one: it reads the bridge's states.
  msg::JointState js;
  const auto until = std::chrono::steady_clock::now() + kDiscovery;
  while (reader.get().states.received() < 100 && std::chrono::steady_clock::now() < until) {
    reader.get().states.waitForData(std::chrono::milliseconds(100));
    while (reader.get().states.take(js)) {
    }
  }
  EXPECT_GE(reader.get().states.received(), 100u);
}

// --- The lockstep pipeline with security on: torques equal the in-process libraries' -----
// (the checks of tests/apps/system/library_check.hpp).

TEST_F(Security, LockstepPipelineWithSecurityEqualsTheLibraries) {
  System sys(203);
  Recorder rec(
      secured(sys.domain(), "monitor"));  // the recorder reads everything, as the monitor may
  runSecuredLockstep(sys, rec, "secured pipeline");
}

// An intruder process without credentials (tests/apps/intake/intruder_main.cpp) makes every
// attack of issue 13 at once against the secured lockstep pipeline: it answers and floods
// torque_command, spoofs and forges joint_state and writes -10 m, empty and future-seq
// contact_pairs, blind (DDS Security lets it read nothing, so it makes up the headers). Security
// on: nothing matches it, no process sees one of its samples, and every command is still the
// libraries' (the security-off half of these attacks is tests/apps/intake/test_intake.cpp).
TEST_F(Security, IntruderProcessWithoutCredentialsMatchesNothingAndChangesNothing) {
  System sys(206);
  Recorder rec(secured(sys.domain(), "monitor"));
  // Attacking before the run starts and until after it ended (stopped below).
  std::size_t intruder = 0;
  runSecuredLockstep(sys, rec, "secured pipeline under attack", [&] {
    launch::ProcessSpec spec = launch::silent(launch::service(
        "intruder", {"--answer", "hold", "--flood", "2000", "--spoof-state", "--foreign-bridge",
                     "1000", "--bad-pairs", "1000", "--blind"}));
    spec.program = std::string(TAUGUARD_BINARY_DIR) + "/tests/tauguard_intruder";
    intruder = sys.launcher().start(spec);
  });
  if (HasFatalFailure()) return;
  // Each process's report after the run: nothing of the intruder reached its intake.
  for (const char* p : {"controller", "collision_server"})
    EXPECT_TRUE(rec.waitForReport(
        p, [](const msg::LatencyReport& r) { return r.cycles() >= kSteps; }, kDiscovery))
        << p << " published no report covering the run";
  ASSERT_TRUE(rec.waitForReport(
      "sim_bridge", [](const msg::LatencyReport& r) { return r.cycles() >= kSteps; }, kDiscovery));
  sys.stop(intruder, SIGTERM);
  ASSERT_TRUE(sys.waitExit(intruder, std::chrono::seconds(30)));
  for (const auto& [name, r] : rec.reports()) {
    SCOPED_TRACE(name);
    EXPECT_EQ(r.intruder_samples(), 0u);
    EXPECT_EQ(r.intruder_writers(), 0u);
    EXPECT_EQ(r.samples_invalid(), 0u);
    EXPECT_EQ(r.samples_foreign(), 0u);
    // No stream ever had two candidates. The bridge has exited by now, so the readers of its
    // joint_state may say NoWriter (1): only the bridge's own stream (torque_command, from the
    // controller still running) must still be pinned.
    EXPECT_NE(r.writer_pin(), static_cast<int>(dds::PinState::Ambiguous)) << "two candidates";
    if (name == "sim_bridge") {
      EXPECT_EQ(r.writer_pin(), static_cast<int>(dds::PinState::Pinned))
          << "the bridge's torque_command stream lost the controller's writer";
    }
  }
  for (const char* topic : {"joint_state", "torque_command"})
    EXPECT_EQ(rec.recorder().pinStatus(topic).dropped, 0u) << topic;
  // The intruder's own account: it sent every kind of attack, and nothing matched or reached it.
  std::ifstream in(sys.path("intruder.log"));
  std::string line, json;
  while (std::getline(in, line))
    if (!line.empty() && line.front() == '{') json = line;
  ASSERT_FALSE(json.empty()) << "the intruder printed no account";
  std::printf("intruder without credentials: %s\n", json.c_str());
  auto number = [&](const std::string& key) {
    const std::size_t at = json.find("\"" + key + "\":");
    return at == std::string::npos ? -1L : std::stol(json.substr(at + key.size() + 3));
  };
  for (const char* key : {"flooded", "foreign", "negative_distance_reports", "empty_reports",
                          "future_seq_reports"})
    EXPECT_GT(number(key), 100) << key << ": the attack did not run";
  EXPECT_EQ(number("answered"), 0) << "it read a state to answer";
  EXPECT_EQ(number("spoofed"), 0) << "it read a state to spoof";
  // "endpoint":{"matched":M} for a writer, {"matched":M,"genuine":G} for a reader (G: samples
  // of other participants' writers). A reader and a writer of one topic in the intruder's
  // participant match each other: at most that one.
  auto endpoint = [&](const std::string& name) {
    std::smatch m;
    if (!std::regex_search(json, m,
                           std::regex("\"" + name +
                                      "\":\\{\"matched\":(-?[0-9]+)(,\"genuine\":(-?[0-9]+))?\\}")))
      return std::pair<long, long>{-1, -1};
    return std::pair<long, long>{std::stol(m[1].str()), m[3].matched ? std::stol(m[3].str()) : -1};
  };
  EXPECT_EQ(endpoint("torque_command_writer").first, 0) << "it matched a secured reader: " << json;
  for (const char* name : {"joint_state_writer", "joint_state_writer_deferred",
                           "contact_pairs_writer", "joint_state_reader", "contact_pairs_reader"}) {
    const auto [matched, genuine] = endpoint(name);
    EXPECT_TRUE(matched == 0 || matched == 1) << name << " matched more than its own: " << json;
    if (std::string(name).ends_with("reader")) {
      EXPECT_EQ(genuine, 0) << name << " received a secured writer's samples: " << json;
    }
  }
}


TEST_F(Security, MissingCredentialsAreNamed) {
  // No traffic: the checks happen before the participant exists (domain 204 nonetheless).
  const fs::path partial = dir_.string() + "-partial";
  fs::create_directories(partial / "controller");
  for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"})
    fs::copy_file(dir_ / f, partial / f);
  fs::copy_file(dir_ / "controller" / "cert.pem", partial / "controller" / "cert.pem");
  fs::copy_file(dir_ / "controller" / "permissions.p7s",
                partial / "controller" / "permissions.p7s");
  auto error = [&](const std::string& folder, const std::string& identity) {
    dds::DdsOptions o = Recorder::options(204);
    o.security_dir = folder;
    try {
      dds::Participant p(o, identity);
    } catch (const dds::DdsError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string no_key = error(partial.string(), "controller");
  EXPECT_NE(no_key.find((partial / "controller" / "key.pem").string()), std::string::npos)
      << no_key;
  EXPECT_NE(no_key.find("missing"), std::string::npos) << no_key;
  const std::string no_identity = error(partial.string(), "monitor");
  EXPECT_NE(no_identity.find("no identity 'monitor'"), std::string::npos) << no_identity;
  const std::string no_folder = error((partial / "nowhere").string(), "controller");
  EXPECT_NE(no_folder.find("no such credentials folder"), std::string::npos) << no_folder;
  const std::string bad_name = error(partial.string(), "../controller");
  EXPECT_NE(bad_name.find("is not a name"), std::string::npos) << bad_name;
  std::error_code ec;
  fs::remove_all(partial, ec);
  // A process given a folder without its identity stops at start-up naming the file.
  System sys(204);
  const auto c = sys.start("controller", {"--robot", source("config/robots/justin19.urdf"),
                                          "--security", dir(), "--security-identity", "nobody"});
  ASSERT_TRUE(sys.waitExit(c, std::chrono::seconds(60)));
  EXPECT_NE(sys.child(c).exit_code, 0);
  std::ifstream log(sys.path("controller.log"));
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_NE(text.str().find("no identity 'nobody'"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace tauguard::test

#pragma once
// Multi-process tests: real tauguard executables, each its own Fast DDS participant, on a
// domain of the test's own, and a recorder participant in the test process.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/dds/endpoints.hpp"
#include "services/dds/stall_recovery.hpp"
#include "services/node/process.hpp"
#include "apps/launch/launcher.hpp"
#include "apps/launch/system_recorder.hpp"

namespace tauguard::test {

inline std::string source(const std::string& rel) {
  return std::string(TAUGUARD_SOURCE_DIR) + "/" + rel;
}
inline std::string homePosture() {
  return "0,0,0,-0.60,1.40,-0.65,1.55,0.85,-0.95,0.25,0.60,1.40,0.65,1.55,-0.85,-0.95,-0.25,0,0";
}

/// Processes of one test, started by the system's launcher (apps/launch/launcher.hpp), logs in
/// a private folder; everything still running is stopped at the end (reverse order), and the
/// logs are printed when the test failed.
class System {
 public:
  explicit System(int domain) : launcher_(options(domain)) {}
  ~System() {
    launcher_.stopAll();
    if (::testing::Test::HasFailure()) {
      for (const auto& e : std::filesystem::directory_iterator(launcher_.logDir())) {
        std::ifstream in(e.path());
        std::stringstream s;
        s << in.rdbuf();
        std::string text = s.str();
        if (text.size() > 6000) text = "...\n" + text.substr(text.size() - 6000);
        std::cerr << "===== " << e.path().filename().string() << " =====\n" << text << "\n";
      }
    }
    std::error_code ec;
    std::filesystem::remove_all(launcher_.logDir(), ec);
  }
  int domain() const { return launcher_.domain(); }
  /// Processes named \p name are started under \p words (its first word an absolute path),
  /// e.g. {"/usr/sbin/ip", "netns", "exec", NS} to run them in network namespace NS.
  void prefix(const std::string& name, std::vector<std::string> words) {
    launcher_.prefix(name, std::move(words));
  }
  /// Starts tauguard_<name> with \p args (the domain is appended); returns its index.
  std::size_t start(const std::string& name, std::vector<std::string> args,
                    const std::string& log_name = "") {
    launch::ProcessSpec s = launch::service(name, std::move(args));
    s.log_name = log_name;
    return launcher_.start(s);
  }
  /// Starts a process that takes no DDS options (the UDP peer).
  std::size_t startPlain(const std::string& name, std::vector<std::string> args) {
    launch::ProcessSpec s = launch::silent(launch::service(name, std::move(args)));
    s.dds = false;
    return launcher_.start(s);
  }
  node::ChildProcess& child(std::size_t i) { return launcher_.child(i); }
  int stop(std::size_t i, int sig) { return launcher_.stop(i, sig); }
  bool waitExit(std::size_t i, std::chrono::seconds timeout) {
    return launcher_.waitExit(i, timeout);
  }
  std::string path(const std::string& file) const { return launcher_.path(file); }
  /// The log of the process started as \p name (its log name), as it is now.
  std::string log(const std::string& name) const {
    std::ifstream in(path(name + ".log"));
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  launch::Launcher& launcher() { return launcher_; }

 private:
  static launch::SystemOptions options(int domain) {
    launch::SystemOptions o;
    o.domain = domain;
    o.bin_dir = TAUGUARD_BINARY_DIR;
    o.log_dir = (std::filesystem::temp_directory_path() /
                 ("tauguard-test-" + std::to_string(::getpid()) + "-" + std::to_string(domain)))
                    .string();
    o.stop_timeout = std::chrono::seconds(10);
    return o;
  }
  launch::Launcher launcher_;
};

/// The test's recorder: a participant of its own and the library's session-aware recorder
/// (apps/launch/system_recorder.hpp) on it, recording states, pairs, commands and reports.
/// Its discovery waits detect a handshake stall (a peer not matched within the policy's bound,
/// docs/security.md, Limits) and recover by recreating the participant and the recorder
/// (services/dds/stall_recovery.hpp): call them before anything relies on the recorder, and
/// take participant() and recorder() anew after them.
class Recorder {
 public:
  /// \p joints: the robot's joint count (samples of another size are dropped; 19: justin19).
  explicit Recorder(int domain, std::uint32_t joints = 19) : Recorder(options(domain), {}, joints) {}
  /// With other DDS options (e.g. DDS Security credentials, tests/apps/security/).
  explicit Recorder(const dds::DdsOptions& o, dds::StallPolicy policy = {},
                    std::uint32_t joints = 19)
      : parts_(
            "test recorder",
            [o, joints](int attempt) {
              return std::make_unique<Parts>(
                  o, attempt == 1 ? "test_recorder" : "test_recorder_" + std::to_string(attempt),
                  joints);
            },
            policy) {}
  dds::Participant& participant() { return parts_.get().participant; }
  node::SystemRecorder& recorder() { return parts_.get().recorder; }
  /// Participants recreated after a stalled discovery.
  int recreations() const { return parts_.recreations(); }
  /// The recorder's default DDS options on \p domain.
  static dds::DdsOptions options(int domain) {
    dds::DdsOptions o;
    o.domain_id = domain;
    o.profiles_file = source("config/dds_profiles.xml");
    return o;
  }
  /// Waits until the contact_pairs and torque_command readers matched a writer each (a
  /// discovery wait before the run starts), recreating a stalled participant.
  bool waitForPairsAndCommandWriters(std::chrono::seconds timeout) {
    return parts_.waitMatched(
        "the collision server's contact_pairs and the controller's torque_command writers",
        [](Parts& p, std::chrono::milliseconds wait) { return p.recorder.waitForWriters(wait); },
        timeout);
  }
  /// Waits until the bridge's joint_state and latency_report writers matched (or a state of
  /// it arrived: a bridge that already finished is no stall), recreating a stalled participant.
  bool waitForBridge(std::chrono::seconds timeout) {
    return parts_.waitMatched(
        "the bridge's joint_state and latency_report writers",
        [](Parts& p, std::chrono::milliseconds wait) {
          const auto until = std::chrono::steady_clock::now() + wait;
          for (;;) {
            if (p.recorder.inspect([](const auto& sessions) { return !sessions.empty(); }))
              return true;
            const auto step = std::chrono::milliseconds(100);
            if (p.recorder.waitForStateWriters(1, step) && p.recorder.waitForReportWriters(1, step))
              return true;
            if (std::chrono::steady_clock::now() >= until) return false;
          }
        },
        timeout);
  }

  // Snapshots of the newest bridge session (tests with one bridge: the run).
  std::map<std::uint64_t, msg::JointState> states() { return recorder().states(); }
  std::map<std::uint64_t, msg::ContactPairs> pairs() { return recorder().pairs(); }
  std::map<std::uint64_t, msg::TorqueCommand> commands() { return recorder().commands(); }
  /// The latest report of each process.
  std::map<std::string, msg::LatencyReport> reports() { return recorder().reports(); }
  std::uint64_t newestState() { return recorder().newestState(); }
  bool waitForState(std::uint64_t seq, std::chrono::seconds timeout) {
    return recorder().waitForState(seq, timeout);
  }
  template <typename Pred>
  bool waitForCommands(Pred pred, std::chrono::seconds timeout) {
    return recorder().waitForCommands(pred, timeout);
  }
  /// After a lockstep run of \p steps states has ended: waits until the recorder holds the last
  /// state and its command (at most \p timeout), so that what is still in flight is recorded
  /// before the checks read it. Not an assertion: a best-effort sample can be lost on the way to
  /// the recorder, and the checks say what is missing.
  void settleAfterLockstep(int steps, std::chrono::seconds timeout = std::chrono::seconds(10)) {
    const auto last = static_cast<std::uint64_t>(steps - 1);
    if (waitForState(last, timeout))
      waitForCommands([&](const auto& c) { return !c.empty() && c.rbegin()->first >= last; },
                      timeout);
  }
  template <typename Pred>
  bool waitForReport(const std::string& process, Pred pred, std::chrono::seconds timeout) {
    return recorder().waitForReport(process, pred, timeout);
  }

 private:
  static node::RecordedStreams streams() {
    node::RecordedStreams s;
    s.contact_pairs = true;
    return s;
  }
  /// The participant and the recorder on it (destroyed in reverse order).
  struct Parts {
    Parts(const dds::DdsOptions& o, const std::string& name, std::uint32_t joints)
        : participant(o, name), recorder(participant, joints, streams()) {}
    dds::Participant participant;
    node::SystemRecorder recorder;
  };
  dds::Recreatable<Parts> parts_;
};

}  // namespace tauguard::test

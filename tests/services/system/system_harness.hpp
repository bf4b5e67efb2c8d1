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
#include "services/node/process.hpp"

namespace tauguard::test {

inline std::string binary(const std::string& name) { return std::string(TAUGUARD_BINARY_DIR) + "/tauguard_" + name; }
inline std::string source(const std::string& rel) { return std::string(TAUGUARD_SOURCE_DIR) + "/" + rel; }
inline std::string homePosture() {
  return "0,0,0,-0.60,1.40,-0.65,1.55,0.85,-0.95,0.25,0.60,1.40,0.65,1.55,-0.85,-0.95,-0.25,0,0";
}

/// Processes of one test, logs in a private folder; everything still running is stopped at
/// the end, and the logs are printed when the test failed.
class System {
 public:
  explicit System(int domain) : domain_(domain) {
    dir_ = std::filesystem::temp_directory_path() / ("tauguard-test-" + std::to_string(::getpid()) + "-" + std::to_string(domain));
    std::filesystem::create_directories(dir_);
  }
  ~System() {
    for (auto& c : children_) node::stopProcess(c, SIGINT, std::chrono::seconds(10));
    if (::testing::Test::HasFailure()) {
      for (const auto& e : std::filesystem::directory_iterator(dir_)) {
        std::ifstream in(e.path());
        std::stringstream s;
        s << in.rdbuf();
        std::string text = s.str();
        if (text.size() > 6000) text = "...\n" + text.substr(text.size() - 6000);
        std::cerr << "===== " << e.path().filename().string() << " =====\n" << text << "\n";
      }
    }
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  int domain() const { return domain_; }
  /// Processes named \p name are started under \p words (its first word an absolute path),
  /// e.g. {"/usr/sbin/ip", "netns", "exec", NS} to run them in network namespace NS.
  void prefix(const std::string& name, std::vector<std::string> words) { prefixes_[name] = std::move(words); }
  /// Starts tauguard_<name> with \p args (the domain is appended); returns its index.
  std::size_t start(const std::string& name, std::vector<std::string> args, const std::string& log_name = "") {
    args.insert(args.begin(), binary(name));
    args.insert(args.end(), {"--domain", std::to_string(domain_)});
    if (auto p = prefixes_.find(name); p != prefixes_.end()) args.insert(args.begin(), p->second.begin(), p->second.end());
    const std::string log = (dir_ / ((log_name.empty() ? name : log_name) + ".log")).string();
    children_.push_back(node::spawnProcess(name, args, log));
    return children_.size() - 1;
  }
  /// Starts a process that takes no DDS options (the UDP peer).
  std::size_t startPlain(const std::string& name, std::vector<std::string> args) {
    args.insert(args.begin(), binary(name));
    children_.push_back(node::spawnProcess(name, args, (dir_ / (name + ".log")).string()));
    return children_.size() - 1;
  }
  node::ChildProcess& child(std::size_t i) { return children_[i]; }
  int stop(std::size_t i, int sig) { return node::stopProcess(children_[i], sig, std::chrono::seconds(10)); }
  bool waitExit(std::size_t i, std::chrono::seconds timeout) { return node::waitProcess(children_[i], timeout); }
  std::string path(const std::string& file) const { return (dir_ / file).string(); }

 private:
  int domain_;
  std::filesystem::path dir_;
  std::vector<node::ChildProcess> children_;
  std::map<std::string, std::vector<std::string>> prefixes_;
};

/// Records every sample of the control streams (deep, non-data-sharing readers) on a thread.
class Recorder {
 public:
  explicit Recorder(int domain) : Recorder(options(domain)) {}
  /// With other DDS options (e.g. DDS Security credentials, tests/services/security/).
  explicit Recorder(const dds::DdsOptions& o) {
    participant_ = std::make_unique<dds::Participant>(o, "test_recorder");
    states_ = std::make_unique<dds::Reader<msg::JointState, msg::JointStatePubSubType>>(*participant_, "joint_state", "recorder.joint_state");
    pairs_ = std::make_unique<dds::Reader<msg::ContactPairs, msg::ContactPairsPubSubType>>(*participant_, "contact_pairs", "recorder.contact_pairs");
    commands_ = std::make_unique<dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType>>(*participant_, "torque_command", "recorder.torque_command");
    reports_ = std::make_unique<dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType>>(*participant_, "latency_report");
    thread_ = std::thread([this] { run(); });
  }
  ~Recorder() {
    stop_ = true;
    thread_.join();
  }
  dds::Participant& participant() { return *participant_; }
  /// The recorder's default DDS options on \p domain.
  static dds::DdsOptions options(int domain) {
    dds::DdsOptions o;
    o.domain_id = domain;
    o.profiles_file = source("config/dds_profiles.xml");
    return o;
  }
  /// Waits until the contact_pairs and torque_command readers matched a writer each (a
  /// discovery wait before the run starts).
  bool waitForPairsAndCommandWriters(std::chrono::seconds timeout) {
    return pairs_->waitForMatched(1, timeout) && commands_->waitForMatched(1, timeout);
  }

  // Snapshots (copied under the lock).
  std::map<std::uint64_t, msg::JointState> states() { std::lock_guard<std::mutex> l(m_); return states_map_; }
  std::map<std::uint64_t, msg::ContactPairs> pairs() { std::lock_guard<std::mutex> l(m_); return pairs_map_; }
  std::map<std::uint64_t, msg::TorqueCommand> commands() { std::lock_guard<std::mutex> l(m_); return commands_map_; }
  /// The latest report of each process.
  std::map<std::string, msg::LatencyReport> reports() { std::lock_guard<std::mutex> l(m_); return reports_map_; }
  std::uint64_t newestState() { std::lock_guard<std::mutex> l(m_); return states_map_.empty() ? 0 : states_map_.rbegin()->first; }
  /// Waits until a state with seq >= \p seq was recorded.
  bool waitForState(std::uint64_t seq, std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> l(m_);
        if (!states_map_.empty() && states_map_.rbegin()->first >= seq) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }
  /// Waits until \p pred(commands) holds (polling the recorded commands).
  template <typename Pred>
  bool waitForCommands(Pred pred, std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> l(m_);
        if (pred(commands_map_)) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  /// Waits until \p process has published a latency report with \p pred true.
  template <typename Pred>
  bool waitForReport(const std::string& process, Pred pred, std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> l(m_);
        auto it = reports_map_.find(process);
        if (it != reports_map_.end() && pred(it->second)) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  void run() {
    msg::JointState js;
    msg::ContactPairs cp;
    msg::TorqueCommand tc;
    msg::LatencyReport lr;
    while (!stop_) {
      states_->waitForData(std::chrono::milliseconds(1));
      std::lock_guard<std::mutex> l(m_);
      // First sample of each seq wins (lockstep re-sends the same state). Samples a foreign
      // participant injects (NaN, wrong size) are not the system's: they are not recorded.
      while (states_->take(js))
        if (finite(js.q(), js.n()) && js.n() == expected_joints_) states_map_.emplace(js.header().seq(), js);
      while (pairs_->take(cp)) pairs_map_.emplace(cp.header().seq(), cp);
      while (commands_->take(tc))
        if (finite(tc.tau(), tc.n()) && tc.n() == expected_joints_) commands_map_.emplace(tc.header().seq(), tc);
      while (reports_->take(lr)) reports_map_[std::string(lr.process().data())] = lr;
    }
  }

  static bool finite(const std::array<double, 64>& a, std::uint32_t n) {
    if (n > 64) return false;
    for (std::uint32_t k = 0; k < n; ++k)
      if (!std::isfinite(a[k])) return false;
    return true;
  }
  std::uint32_t expected_joints_ = 19;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<msg::JointState, msg::JointStatePubSubType>> states_;
  std::unique_ptr<dds::Reader<msg::ContactPairs, msg::ContactPairsPubSubType>> pairs_;
  std::unique_ptr<dds::Reader<msg::TorqueCommand, msg::TorqueCommandPubSubType>> commands_;
  std::unique_ptr<dds::Reader<msg::LatencyReport, msg::LatencyReportPubSubType>> reports_;
  std::mutex m_;
  std::map<std::uint64_t, msg::JointState> states_map_;
  std::map<std::uint64_t, msg::ContactPairs> pairs_map_;
  std::map<std::uint64_t, msg::TorqueCommand> commands_map_;
  std::map<std::string, msg::LatencyReport> reports_map_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace tauguard::test

#include "system_recorder.hpp"

#include <cmath>
#include <stdexcept>

#include "services/node/node_runtime.hpp"

namespace tauguard::node {

SystemRecorder::SystemRecorder(dds::Participant& participant, std::uint32_t joints,
                               RecordedStreams streams)
    : joints_(joints) {
  using namespace tauguard::msg;
  if (!streams.joint_state && !streams.contact_pairs && !streams.torque_command &&
      !streams.controller_status && !streams.latency_report && !streams.obstacles)
    throw std::invalid_argument("SystemRecorder: no stream to record");
  // What the legitimate writers published (services/dds/writer_pin.hpp): an intruder's samples
  // are counted (pinStatus), not recorded as the system's. Filtered in the receive thread into a
  // mailbox as deep as the profile's history, so a flood cannot push the system's samples out
  // while this recorder's thread is descheduled.
  const dds::DdsOptions& o = participant.options();
  const dds::Partition from =
      streams.from_observer_copies ? dds::Partition::Observers : dds::Partition::Control;
  if (streams.joint_state)
    states_ = std::make_unique<dds::Reader<JointState, JointStatePubSubType>>(
        participant, "joint_state", "recorder.joint_state", dds::controlStreamPin(o, "joint_state"),
        dds::Delivery::Mailbox, nullptr, from);
  if (streams.contact_pairs)
    pairs_ = std::make_unique<dds::Reader<ContactPairs, ContactPairsPubSubType>>(
        participant, "contact_pairs", "recorder.contact_pairs",
        dds::controlStreamPin(o, "contact_pairs"), dds::Delivery::Mailbox, nullptr, from);
  if (streams.torque_command)
    commands_ = std::make_unique<dds::Reader<TorqueCommand, TorqueCommandPubSubType>>(
        participant, "torque_command", "recorder.torque_command",
        dds::controlStreamPin(o, "torque_command"), dds::Delivery::Mailbox, nullptr, from);
  if (streams.controller_status)
    statuses_ = std::make_unique<dds::Reader<ControllerStatus, ControllerStatusPubSubType>>(
        participant, "controller_status", "recorder.controller_status", from);
  if (streams.latency_report)
    reports_reader_ = std::make_unique<dds::Reader<LatencyReport, LatencyReportPubSubType>>(
        participant, "latency_report");
  if (streams.obstacles)
    obstacles_ =
        std::make_unique<dds::Reader<ObstacleSet, ObstacleSetPubSubType>>(participant, "obstacles");
  thread_ = std::thread([this] { run(); });
}

SystemRecorder::~SystemRecorder() {
  stop_ = true;
  if (states_)
    states_->wake();
  else if (commands_)
    commands_->wake();
  else if (pairs_)
    pairs_->wake();
  else if (statuses_)
    statuses_->wake();
  else if (reports_reader_)
    reports_reader_->wake();
  else
    obstacles_->wake();
  thread_.join();
}

bool SystemRecorder::systemSample(const std::array<double, 64>& values, std::uint32_t n) const {
  if (n != joints_ || n > values.size()) return false;
  for (std::uint32_t k = 0; k < n; ++k)
    if (!std::isfinite(values[k])) return false;
  return true;
}

RecordedSession& SystemRecorder::session(std::uint64_t bridge_id) {
  for (auto it = sessions_.rbegin(); it != sessions_.rend(); ++it)
    if (it->bridge_id == bridge_id) return *it;
  sessions_.emplace_back();
  sessions_.back().bridge_id = bridge_id;
  return sessions_.back();
}

void SystemRecorder::run() {
  msg::JointState js;
  msg::ContactPairs cp;
  msg::TorqueCommand tc;
  msg::ControllerStatus cs;
  msg::LatencyReport lr;
  msg::ObstacleSet os;
  while (!stop_) {
    // Blocks on the busiest stream recorded (1 ms at most: the other streams are taken too).
    if (states_)
      states_->waitForData(std::chrono::milliseconds(1));
    else if (commands_)
      commands_->waitForData(std::chrono::milliseconds(1));
    else if (pairs_)
      pairs_->waitForData(std::chrono::milliseconds(1));
    else if (statuses_)
      statuses_->waitForData(std::chrono::milliseconds(1));
    else if (reports_reader_)
      reports_reader_->waitForData(std::chrono::milliseconds(20));
    else
      obstacles_->waitForData(std::chrono::milliseconds(20));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // Obstacle sets before the states: a set taken in this round was received before them.
      if (obstacles_)
        while (obstacles_->take(os)) obstacle_sets_.push_back({node::monotonicNs(), os});
      if (states_)
        while (states_->take(js)) {
          if (systemSample(js.q(), js.n()) && systemSample(js.dq(), js.n()) &&
              systemSample(js.tau_measured(), js.n())) {
            RecordedSession& rs = session(js.header().bridge_id());
            if (rs.states.emplace(js.header().seq(), js).second && obstacles_)
              rs.state_received_ns.emplace(js.header().seq(), node::monotonicNs());
          } else
            ++rejected_states_;
        }
      if (pairs_)
        while (pairs_->take(cp))
          session(cp.header().bridge_id()).pairs.emplace(cp.header().seq(), cp);
      if (commands_)
        while (commands_->take(tc)) {
          if (systemSample(tc.tau(), tc.n()))
            session(tc.header().bridge_id()).commands.emplace(tc.header().seq(), tc);
          else
            ++rejected_commands_;
        }
      if (statuses_)
        while (statuses_->take(cs))
          session(cs.header().bridge_id()).statuses.emplace(cs.header().seq(), cs);
      if (reports_reader_)
        while (reports_reader_->take(lr)) {
          const std::string name = lr.process().data();
          reports_[name] = lr;
          report_history_.push_back(lr);
          report_times_[name] = std::chrono::steady_clock::now();
        }
    }
    cv_.notify_all();
  }
}

std::vector<RecordedSession> SystemRecorder::sessions() {
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_;
}

RecordedSession SystemRecorder::newest() {
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_.empty() ? RecordedSession{} : sessions_.back();
}

std::map<std::string, msg::LatencyReport> SystemRecorder::reports() {
  std::lock_guard<std::mutex> lock(mutex_);
  return reports_;
}

std::map<std::string, std::chrono::steady_clock::time_point> SystemRecorder::reportTimes() {
  std::lock_guard<std::mutex> lock(mutex_);
  return report_times_;
}

std::vector<msg::LatencyReport> SystemRecorder::reportHistory() {
  std::lock_guard<std::mutex> lock(mutex_);
  return report_history_;
}

std::vector<RecordedObstacleSet> SystemRecorder::obstacleSets(std::size_t from) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (from >= obstacle_sets_.size()) return {};
  return {obstacle_sets_.begin() + static_cast<std::ptrdiff_t>(from), obstacle_sets_.end()};
}

std::uint64_t SystemRecorder::newestState() {
  std::lock_guard<std::mutex> lock(mutex_);
  return sessions_.empty() || sessions_.back().states.empty()
             ? 0
             : sessions_.back().states.rbegin()->first;
}

bool SystemRecorder::waitForWriters(std::chrono::milliseconds timeout) {
  return (!pairs_ || pairs_->waitForMatched(1, timeout)) &&
         (!commands_ || commands_->waitForMatched(1, timeout));
}

bool SystemRecorder::waitForState(std::uint64_t seq, std::chrono::milliseconds timeout) {
  return waitFor(
      [&](const std::vector<RecordedSession>& s) {
        return !s.empty() && !s.back().states.empty() && s.back().states.rbegin()->first >= seq;
      },
      timeout);
}

}  // namespace tauguard::node

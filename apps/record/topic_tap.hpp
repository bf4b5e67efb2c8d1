#pragma once
/// \file
/// Every tauguard topic as CDR bytes: one DDS reader per topic (the recorder.* QoS profile where
/// the profiles file has one, else the topic's own), each sample serialized back to the CDR it
/// travelled as (encapsulation header included, as MCAP's "cdr" encoding and Foxglove expect),
/// handed to a sink on the tap's own thread. The listener callbacks only wake that thread.
/// Used by `tauguard record` (MCAP files) and tauguard_viz (the Foxglove WebSocket bridge); the
/// table of topics is also what `tauguard replay` publishes.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "services/dds/participant.hpp"

namespace tauguard::record {

/// One tauguard topic: its DDS name and its IDL type's fully qualified name.
struct TopicInfo {
  std::string topic;  ///< e.g. "joint_state"
  std::string type;   ///< e.g. "tauguard::msg::JointState" (the MCAP/Foxglove schema name)
};

/// Every topic of the system (DESIGN.md §2), in the IDL's order.
const std::vector<TopicInfo>& allTopics();

/// The text of idl/tauguard_msgs.idl (compiled in): the omgidl schema of every topic.
const std::string& idlText();

/// \throws std::invalid_argument for a name that is not a tauguard topic.
std::vector<TopicInfo> selectTopics(const std::vector<std::string>& names);

/// A sample as received: index in the tap's topic list, receive time (CLOCK_REALTIME, ns),
/// the writer's source timestamp (ns), the CDR bytes.
using SampleSink =
    std::function<void(std::size_t topic, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                       const std::uint8_t* cdr, std::size_t size)>;

class TopicTap {
 public:
  /// Subscribes to \p topics on \p participant (which must outlive the tap) and calls \p sink
  /// for every sample, from the tap's thread, until destruction.
  TopicTap(dds::Participant& participant, std::vector<TopicInfo> topics, SampleSink sink);
  ~TopicTap();
  TopicTap(const TopicTap&) = delete;
  TopicTap& operator=(const TopicTap&) = delete;

  const std::vector<TopicInfo>& topics() const { return topics_; }
  /// Writers matched on topic \p i.
  int matched(std::size_t i) const;
  /// Samples handed to the sink so far.
  std::uint64_t samples() const { return samples_.load(); }

  struct TopicReader;  // type-erased typed reader (topic_tap.cpp)

 private:
  void run();

  std::vector<TopicInfo> topics_;
  SampleSink sink_;
  std::vector<std::unique_ptr<TopicReader>> readers_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> samples_{0};
  std::thread thread_;
};

/// A writer for any tauguard topic that publishes CDR bytes (deserialized into the IDL type,
/// then written): what `tauguard replay` uses.
class TopicWriter {
 public:
  TopicWriter(dds::Participant& participant, const TopicInfo& topic);
  ~TopicWriter();
  TopicWriter(const TopicWriter&) = delete;
  TopicWriter& operator=(const TopicWriter&) = delete;
  /// \throws std::runtime_error if the bytes are not a sample of the topic's type.
  void write(const std::uint8_t* cdr, std::size_t size);
  int matched() const;
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tauguard::record

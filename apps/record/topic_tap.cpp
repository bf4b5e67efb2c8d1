#include "topic_tap.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "apps/record/canonical.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/dds/observer_copy.hpp"

namespace tauguard::record {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

extern const char* const kIdlText;  // generated from idl/tauguard_msgs.idl (apps/CMakeLists.txt)

const std::vector<TopicInfo>& allTopics() {
  static const std::vector<TopicInfo> topics = {
      {"joint_state", "tauguard::msg::JointState"},
      {"torque_command", "tauguard::msg::TorqueCommand"},
      {"contact_pairs", "tauguard::msg::ContactPairs"},
      {"task_target", "tauguard::msg::TaskTarget"},
      {"controller_status", "tauguard::msg::ControllerStatus"},
      {"latency_report", "tauguard::msg::LatencyReport"},
      {"robot_description", "tauguard::msg::RobotDescription"},
      {"collision_description", "tauguard::msg::CollisionDescription"},
      {"controller_description", "tauguard::msg::ControllerDescription"},
      {"obstacles", "tauguard::msg::ObstacleSet"},
  };
  return topics;
}

const std::string& idlText() {
  static const std::string text = kIdlText;
  return text;
}

std::vector<TopicInfo> selectTopics(const std::vector<std::string>& names) {
  std::vector<TopicInfo> out;
  for (const auto& n : names) {
    bool found = false;
    for (const auto& t : allTopics())
      if (t.topic == n) {
        out.push_back(t);
        found = true;
      }
    if (!found) {
      std::string known;
      for (const auto& t : allTopics()) known += (known.empty() ? "" : ", ") + t.topic;
      throw std::invalid_argument("unknown topic '" + n + "' (topics: " + known + ")");
    }
  }
  return out;
}

namespace {

/// The QoS profiles of a topic's readers and writers: the recorder's deeper reader where the
/// profiles file has one; the description topics share robot_description's (as the monitor).
std::string profileOf(const std::string& topic) {
  if (topic == "collision_description" || topic == "controller_description")
    return "robot_description";
  return topic;
}

/// The TypeSupport of a topic, by name.
template <typename Fn>
auto withType(const std::string& topic, Fn&& fn) {
  using namespace tauguard::msg;
  if (topic == "joint_state") return fn(JointState{}, JointStatePubSubType{});
  if (topic == "torque_command") return fn(TorqueCommand{}, TorqueCommandPubSubType{});
  if (topic == "contact_pairs") return fn(ContactPairs{}, ContactPairsPubSubType{});
  if (topic == "task_target") return fn(TaskTarget{}, TaskTargetPubSubType{});
  if (topic == "controller_status") return fn(ControllerStatus{}, ControllerStatusPubSubType{});
  if (topic == "latency_report") return fn(LatencyReport{}, LatencyReportPubSubType{});
  if (topic == "robot_description") return fn(RobotDescription{}, RobotDescriptionPubSubType{});
  if (topic == "collision_description")
    return fn(CollisionDescription{}, CollisionDescriptionPubSubType{});
  if (topic == "controller_description")
    return fn(ControllerDescription{}, ControllerDescriptionPubSubType{});
  if (topic == "obstacles") return fn(ObstacleSet{}, ObstacleSetPubSubType{});
  throw std::invalid_argument("unknown topic '" + topic + "'");
}

}  // namespace

struct TopicTap::TopicReader : fdds::DataReaderListener {
  virtual ~TopicReader() = default;
  /// Takes one sample and serializes it into payload; false when none is waiting.
  virtual bool takeSerialized(SerializedPayload_t& payload, std::uint64_t& source_ns) = 0;
  fdds::DataReader* reader = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::function<void()> wake;
  std::atomic<int> matched{0};
  void on_data_available(fdds::DataReader*) override { wake(); }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched = s.current_count;
  }
};

namespace {

template <typename T, typename PubSub>
struct TypedReader final : TopicTap::TopicReader {
  TypedReader(dds::Participant& p, const std::string& topic, std::function<void()> w) {
    wake = std::move(w);
    // The 1 kHz control streams from the copies the control processes publish for observers
    // (services/dds/observer_copy.hpp): this reader never adds to the loop's sends.
    subscriber =
        dds::observedStream(topic) ? p.subscriber(dds::Partition::Observers) : p.subscriber();
    auto* t = p.topic(topic, fdds::TypeSupport(new PubSub()));
    const std::string recorder = "recorder." + topic;
    fdds::DataReaderQos qos;
    const bool deep =
        subscriber->get_datareader_qos_from_profile(recorder, qos) == ReturnCode_t::RETCODE_OK;
    const std::string profile = deep ? recorder : profileOf(topic);
    reader = subscriber->create_datareader_with_profile(t, profile, this);
    if (!reader)
      throw dds::DdsError("create reader for " + topic + " with profile '" + profile + "' failed");
    payload.reserve(type.getSerializedSizeProvider(&sample)() + 64);
  }
  ~TypedReader() override {
    reader->set_listener(nullptr);
    subscriber->delete_datareader(reader);
  }
  bool takeSerialized(SerializedPayload_t& out, std::uint64_t& source_ns) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!serializeCanonical(sample, type, out)) continue;
      source_ns = static_cast<std::uint64_t>(info.source_timestamp.to_ns());
      return true;
    }
    return false;
  }
  T sample;
  PubSub type;
  SerializedPayload_t payload;
};

}  // namespace

TopicTap::TopicTap(dds::Participant& participant, std::vector<TopicInfo> topics, SampleSink sink)
    : topics_(std::move(topics)), sink_(std::move(sink)) {
  auto wake = [this] {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    cv_.notify_one();
  };
  for (const auto& t : topics_)
    readers_.push_back(withType(t.topic, [&](auto sample, auto type) {
      return std::unique_ptr<TopicReader>(
          new TypedReader<decltype(sample), decltype(type)>(participant, t.topic, wake));
    }));
  thread_ = std::thread([this] { run(); });
}

TopicTap::~TopicTap() {
  stop_ = true;
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  readers_.clear();
}

int TopicTap::matched(std::size_t i) const {
  return readers_.at(i)->matched.load();
}

void TopicTap::run() {
  SerializedPayload_t payload(1 << 16);
  while (!stop_) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(100), [&] { return pending_ || stop_.load(); });
      pending_ = false;
    }
    // Round robin over the topics until none has a sample waiting (also once more on stop:
    // what arrived before the stop is handed on).
    bool any = true;
    int passes_after_stop = 0;
    while (any && (!stop_ || ++passes_after_stop < 4096)) {
      any = false;
      for (std::size_t i = 0; i < readers_.size(); ++i) {
        std::uint64_t source_ns = 0;
        if (!readers_[i]->takeSerialized(payload, source_ns)) continue;
        any = true;
        ++samples_;
        sink_(i, static_cast<std::uint64_t>(dds::systemNs()), source_ns, payload.data,
              payload.length);
      }
    }
  }
}

struct TopicWriter::Impl {
  virtual ~Impl() = default;
  virtual void write(const std::uint8_t* cdr, std::size_t size) = 0;
  fdds::DataWriter* writer = nullptr;
  fdds::Publisher* publisher = nullptr;
  std::string topic;
};

namespace {

template <typename T, typename PubSub>
struct TypedWriter final : TopicWriter::Impl {
  TypedWriter(dds::Participant& p, const std::string& name) {
    topic = name;
    // A replay is for observers (the monitor, the viewer): the control streams go to the
    // observers' partition, where no bridge or controller reads (services/dds/observer_copy.hpp).
    const bool observed = dds::observedStream(name);
    publisher = observed ? p.publisher(dds::Partition::Observers) : p.publisher();
    auto* t = p.topic(name, fdds::TypeSupport(new PubSub()));
    const std::string profile = observed ? "observer." + name : profileOf(name);
    writer = publisher->create_datawriter_with_profile(t, profile);
    if (!writer)
      throw dds::DdsError("create writer for " + name + " with profile '" + profile + "' failed");
  }
  ~TypedWriter() override { publisher->delete_datawriter(writer); }
  void write(const std::uint8_t* cdr, std::size_t size) override {
    if (payload.max_size < size) payload.reserve(static_cast<std::uint32_t>(size));
    std::memcpy(payload.data, cdr, size);
    payload.length = static_cast<std::uint32_t>(size);
    payload.pos = 0;
    if (!type.deserialize(&payload, &sample))
      throw std::runtime_error(topic + ": a recorded sample is not a " + type.getName());
    writer->write(&sample);
  }
  T sample;
  PubSub type;
  SerializedPayload_t payload{1 << 16};
};

}  // namespace

TopicWriter::TopicWriter(dds::Participant& participant, const TopicInfo& topic) {
  impl_ = withType(topic.topic, [&](auto sample, auto type) {
    return std::unique_ptr<Impl>(
        new TypedWriter<decltype(sample), decltype(type)>(participant, topic.topic));
  });
}

TopicWriter::~TopicWriter() = default;

void TopicWriter::write(const std::uint8_t* cdr, std::size_t size) {
  impl_->write(cdr, size);
}

int TopicWriter::matched() const {
  fdds::PublicationMatchedStatus s;
  impl_->writer->get_publication_matched_status(s);
  return s.current_count;
}

}  // namespace tauguard::record

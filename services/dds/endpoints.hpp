#pragma once
/// \file
/// Typed writer and reader over a Participant, with QoS from the profile named after the
/// topic, matched-endpoint counts for discovery waits, and deadline misses: from Fast DDS's
/// listener callbacks, and for the control streams from the gaps between samples (their
/// deadline is the profile "deadline.<profile>", checked here, not by Fast DDS:
/// services/latency/gap_deadline.hpp says why). Listener callbacks only count and notify; the work
/// happens on threads the process owns.

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "participant.hpp"
#include "services/latency/gap_deadline.hpp"

namespace tauguard::dds {

template <typename T, typename PubSubType>
class Writer : private eprosima::fastdds::dds::DataWriterListener {
 public:
  /// QoS from the profile named \p profile, by default the topic's name.
  Writer(Participant& p, const std::string& topic_name, const std::string& profile = "")
      : participant_(p) {
    const std::string prof = profile.empty() ? topic_name : profile;
    auto* t = p.topic(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    writer_ = p.publisher()->create_datawriter_with_profile(t, prof, this);
    if (!writer_)
      throw DdsError("create writer for " + topic_name + " with profile '" + prof + "' failed");
    eprosima::fastdds::dds::DataWriterQos q;
    if (p.publisher()->get_datawriter_qos_from_profile("deadline." + prof, q) ==
        ReturnCode_t::RETCODE_OK)
      gap_.setPeriod(q.deadline().period.to_ns());
  }
  ~Writer() override {
    if (writer_) {
      writer_->set_listener(nullptr);
      participant_.publisher()->delete_datawriter(writer_);
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const T& sample) {
    gap_.observe(std::chrono::duration_cast<std::chrono::nanoseconds>(
                     std::chrono::steady_clock::now().time_since_epoch())
                     .count());
    return writer_->write(const_cast<T*>(&sample));
  }
  int matched() const { return matched_.load(); }
  /// Reliable writers: waits until every matched reader acknowledged what was written.
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<double>(timeout.count()) * 1e-3)) == ReturnCode_t::RETCODE_OK;
  }
  /// Waits until at least \p n readers match; false on time-out.
  bool waitForMatched(int n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return matched_.load() >= n; });
  }
  std::uint64_t deadlineMissed() const { return deadline_missed_.load() + gap_.missed(); }

 private:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      matched_ = s.current_count;
    }
    cv_.notify_all();
  }
  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus&) override {
    ++deadline_missed_;
  }

  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  latency::GapDeadline gap_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
};

template <typename T, typename PubSubType>
class Reader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  /// QoS from the profile named \p profile, by default the topic's name.
  Reader(Participant& p, const std::string& topic_name, const std::string& profile = "")
      : participant_(p) {
    const std::string prof = profile.empty() ? topic_name : profile;
    auto* t = p.topic(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    reader_ = p.subscriber()->create_datareader_with_profile(t, prof, this);
    if (!reader_)
      throw DdsError("create reader for " + topic_name + " with profile '" + prof + "' failed");
    eprosima::fastdds::dds::DataReaderQos q;
    if (p.subscriber()->get_datareader_qos_from_profile("deadline." + prof, q) ==
        ReturnCode_t::RETCODE_OK)
      gap_.setPeriod(q.deadline().period.to_ns());
  }
  ~Reader() override {
    if (reader_) {
      reader_->set_listener(nullptr);
      participant_.subscriber()->delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the next valid sample, if any (non-blocking). Invalid-data notifications
  /// (disposals, unregistrations) are skipped.
  bool take(T& out) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        ++received_;
        gap_.observe(std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::steady_clock::now().time_since_epoch())
                         .count());
        return true;
      }
    }
    return false;
  }
  /// Takes the newest valid sample, discarding older ones.
  bool takeLatest(T& out) {
    bool any = false;
    while (take(out)) any = true;
    return any;
  }
  /// Takes every waiting sample and keeps the newest one that \p valid accepts in \p out;
  /// the rejected ones are counted in \p invalid (and never reach the caller). \p scratch
  /// receives each sample first, so \p out is only overwritten by a valid one.
  template <typename Valid>
  bool takeLatestValid(T& out, T& scratch, Valid&& valid, std::uint64_t& invalid) {
    bool any = false;
    while (take(scratch)) {
      if (valid(scratch)) {
        out = scratch;
        any = true;
      } else {
        ++invalid;
      }
    }
    return any;
  }
  /// Blocks until data may be available or the time-out passes.
  bool waitForData(std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool ok = cv_.wait_for(lock, timeout, [&] { return data_flag_; });
    data_flag_ = false;
    return ok;
  }
  /// Wakes a waitForData (e.g. on shutdown).
  void wake() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      data_flag_ = true;
    }
    cv_.notify_all();
  }
  int matched() const { return matched_.load(); }
  bool waitForMatched(int n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return matched_.load() >= n; });
  }
  int historyDepth() const { return reader_->get_qos().history().depth; }
  std::uint64_t deadlineMissed() const { return deadline_missed_.load() + gap_.missed(); }
  std::uint64_t received() const { return received_.load(); }
  std::uint64_t lost() const { return lost_.load(); }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader*) override { wake(); }
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      matched_ = s.current_count;
    }
    cv_.notify_all();
  }
  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastrtps::RequestedDeadlineMissedStatus&) override {
    ++deadline_missed_;
  }
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& s) override {
    lost_ = static_cast<std::uint64_t>(s.total_count);
  }

  Participant& participant_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  latency::GapDeadline gap_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> deadline_missed_{0}, received_{0}, lost_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool data_flag_ = false;
};

}  // namespace tauguard::dds

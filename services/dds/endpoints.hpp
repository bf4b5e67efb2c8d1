#pragma once
/// \file
/// Typed writer and reader over a Participant, with QoS from the profile named after the
/// topic, matched-endpoint counts for discovery waits, and deadline misses: from Fast DDS's
/// listener callbacks, and for the control streams from the gaps between samples (their
/// deadline is the profile "deadline.<profile>", checked here, not by Fast DDS:
/// services/latency/gap_deadline.hpp says why). Readers of the control streams are pinned to
/// their legitimate writer (writer_pin.hpp): the receive thread takes each sample, drops and
/// counts those of other writers before anything the control path reads, and hands the
/// legitimate ones over with one wake-up (a mailbox and a condition variable, or a callback in
/// the receive thread itself; docs/dds.md).

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "participant.hpp"
#include "services/latency/gap_deadline.hpp"

namespace tauguard::dds {

template <typename T, typename PubSubType>
class Writer : private eprosima::fastdds::dds::DataWriterListener {
 public:
  /// QoS from the profile named \p profile, by default the topic's name; in the control
  /// partition, or in the observers' (observer_copy.hpp).
  Writer(Participant& p, const std::string& topic_name, const std::string& profile = "",
         Partition partition = Partition::Control)
      : publisher_(p.publisher(partition)) {
    const std::string prof = profile.empty() ? topic_name : profile;
    auto* t = p.topic(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    writer_ = publisher_->create_datawriter_with_profile(t, prof, this);
    if (!writer_)
      throw DdsError("create writer for " + topic_name + " with profile '" + prof + "' failed");
    eprosima::fastdds::dds::DataWriterQos q;
    if (publisher_->get_datawriter_qos_from_profile("deadline." + prof, q) ==
        ReturnCode_t::RETCODE_OK)
      gap_.setPeriod(q.deadline().period.to_ns());
  }
  ~Writer() override {
    if (writer_) {
      writer_->set_listener(nullptr);
      publisher_->delete_datawriter(writer_);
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
  /// As write, with the source timestamp \p source_ns (system clock, ns since the epoch)
  /// instead of now: a copy keeps its original's (observer_copy.hpp).
  bool write(const T& sample, std::int64_t source_ns) {
    const eprosima::fastrtps::Time_t stamp(static_cast<std::int32_t>(source_ns / 1'000'000'000),
                                           static_cast<std::uint32_t>(source_ns % 1'000'000'000));
    return writer_->write_w_timestamp(const_cast<T*>(&sample),
                                      eprosima::fastdds::dds::HANDLE_NIL,
                                      stamp) == ReturnCode_t::RETCODE_OK;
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

  eprosima::fastdds::dds::Publisher* publisher_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  latency::GapDeadline gap_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
};

/// What a pinned reader reports about its stream's writers (latency_report, the alarm).
/// Fixed-size: taken once a second from the control loop, nothing allocates.
struct PinStatus {
  std::array<char, 24> topic{};
  PinState state = PinState::NoWriter;
  std::uint64_t accepted = 0;  ///< samples of the legitimate writer
  std::uint64_t dropped = 0;   ///< samples of every other writer: dropped in the receive thread
  int dropping_writers = 0;    ///< writers with dropped samples
  std::array<char, 32> intruder_participant{};  ///< of the newest dropped sample
  std::array<char, 36> intruder_guid{};
  std::int64_t intruder_ns = 0;               ///< when it was dropped (monotonic)
  std::array<char, 32> pinned_participant{};  ///< the writer accepted now, if any
  std::array<char, 36> pinned_guid{};
};

template <std::size_t N>
void copyText(std::array<char, N>& out, const std::string& text) {
  const std::size_t n = std::min(text.size(), N - 1);
  std::copy(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(n), out.begin());
  out[n] = '\0';
}
template <std::size_t N>
void copyText(std::array<char, N>& out, const Guid& g) {
  guidText(g, out.data());
}

/// How a reader hands samples to the process.
enum class Delivery {
  /// The listener wakes a condition variable, the owner's thread takes from the DDS history
  /// (descriptions, monitor, recorder: every writer accepted).
  Direct,
  /// Samples are taken in Fast DDS's receive thread, filtered by writer there (a flood of
  /// another writer cannot displace the legitimate sample), kept in a mailbox as deep as the
  /// profile's history, and the owner's thread is woken once.
  Mailbox,
  /// As Mailbox, but each accepted sample is handed to a callback in the receive thread: no
  /// second thread on the hop (one wake-up). The callback must not block.
  Callback,
  /// The owner's thread waits on a Fast DDS WaitSet (the reader's data-available condition) and
  /// takes and filters there (the ping-pong benchmark's variant; no filtering before the history).
  WaitSet,
};

/// Monotonic clock [ns]: the writer pin's silence window.
inline std::int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// System clock [ns since the epoch]: the clock of Fast DDS's source timestamps (a copy's,
/// observer_copy.hpp), of a recording's receive times, of `tauguard target`'s sequence.
inline std::int64_t systemNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

template <typename T, typename PubSubType>
class Reader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&)>;

  /// Every writer accepted (Delivery::Direct). QoS from the profile named \p profile, by
  /// default the topic's name; in the control partition, or in the observers' (the copies of
  /// the control streams: observer_copy.hpp).
  Reader(Participant& p, const std::string& topic_name, const std::string& profile = "",
         Partition partition = Partition::Control)
      : Reader(p, topic_name, profile, std::nullopt, Delivery::Direct, nullptr, partition) {}

  /// A control stream: only its legitimate writer (\p pin: writer_pin.hpp) is accepted, filtered
  /// in the receive thread; \p delivery Mailbox, Callback (with \p callback) or WaitSet; the
  /// stream itself, or its observers' copy (written by the same participant).
  Reader(Participant& p, const std::string& topic_name, const std::string& profile, WriterPin pin,
         Delivery delivery = Delivery::Mailbox, Callback callback = nullptr,
         Partition partition = Partition::Control)
      : Reader(p, topic_name, profile, std::optional<WriterPin>(std::move(pin)), delivery,
               std::move(callback), partition) {}

  ~Reader() override {
    if (observer_ >= 0) participant_.removeNameObserver(observer_);
    // A drain in progress finishes (it may take samples: this thread holds no lock it needs);
    // a notification after this sees closing_ and returns at once.
    closing_ = true;
    while (notifications_.load() != 0) std::this_thread::yield();
    if (reader_) reader_->set_listener(nullptr);
    if (reader_) {
      if (waitset_) {
        waitset_->detach_condition(reader_->get_statuscondition());
        waitset_.reset();
      }
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the next valid sample, if any (non-blocking): of the legitimate writer only on a
  /// pinned reader. Invalid-data notifications (disposals, unregistrations) are skipped.
  bool take(T& out) {
    if (delivery_ == Delivery::Mailbox) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (box_count_ == 0) return false;
      out = box_[box_head_];
      box_head_ = (box_head_ + 1) % box_.size();
      --box_count_;
      ++received_;
      return true;
    }
    if (delivery_ == Delivery::Callback) return false;  // handed to the callback
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (pin_ && !admit(info)) continue;
      ++received_;
      gap_.observe(steadyNs());
      return true;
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
    if (waitset_) {
      eprosima::fastdds::dds::ConditionSeq active;
      return waitset_->wait(active,
                            eprosima::fastrtps::Duration_t(
                                static_cast<std::int32_t>(timeout.count() / 1'000'000'000),
                                static_cast<std::uint32_t>(timeout.count() % 1'000'000'000))) ==
             ReturnCode_t::RETCODE_OK;
    }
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
  bool pinned() const { return pin_.has_value(); }
  /// The writer pin's view now (a pinned reader; the caller's thread, not the hot path).
  PinStatus pinStatus() const {
    PinStatus s;
    if (!pin_) return s;
    std::lock_guard<std::mutex> lock(mutex_);
    const std::int64_t now = steadyNs();
    copyText(s.topic, pin_->topic());
    s.state = pin_->state(now);
    s.accepted = pin_->acceptedTotal();
    s.dropped = pin_->droppedTotal();
    s.dropping_writers = pin_->droppingWriters();
    if (const WriterPin::WriterInfo* w = pin_->newestIntruder()) {
      copyText(s.intruder_participant, w->participant);
      copyText(s.intruder_guid, w->guid);
      s.intruder_ns = pin_->newestIntruderNs();
    }
    if (const auto g = pin_->pinned(now)) {
      copyText(s.pinned_guid, *g);
      for (const auto& w : pin_->writers())
        if (w.guid == *g) copyText(s.pinned_participant, w.participant);
    }
    return s;
  }
  /// Per-writer counts (a pinned reader): copies, for tests and the alarm.
  std::vector<WriterPin::WriterInfo> writers() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pin_ ? pin_->writers() : std::vector<WriterPin::WriterInfo>{};
  }

 private:
  Reader(Participant& p, const std::string& topic_name, const std::string& profile,
         std::optional<WriterPin> pin, Delivery delivery, Callback callback, Partition partition)
      : participant_(p),
        subscriber_(p.subscriber(partition)),
        pin_(std::move(pin)),
        delivery_(delivery),
        callback_(std::move(callback)) {
    if (delivery_ == Delivery::Callback && !callback_)
      throw DdsError("reader for " + topic_name + ": Delivery::Callback without a callback");
    if (pin_)  // names that discovery learns after the match (normally before it)
      observer_ =
          p.addNameObserver([this](const Participant::Prefix& prefix, const std::string& name) {
            std::lock_guard<std::mutex> lock(mutex_);
            pin_->participantNamed(prefix, name);
          });
    const std::string prof = profile.empty() ? topic_name : profile;
    auto* t = p.topic(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    eprosima::fastdds::dds::StatusMask mask = eprosima::fastdds::dds::StatusMask::all();
    if (delivery_ == Delivery::WaitSet) {  // data_available goes to the WaitSet, not the listener
      mask = eprosima::fastdds::dds::StatusMask::subscription_matched();
      mask << eprosima::fastdds::dds::StatusMask::requested_deadline_missed()
           << eprosima::fastdds::dds::StatusMask::sample_lost();
    }
    // A sample may arrive as soon as the DataReader exists, before the reader is complete (its
    // mailbox sized): notifications until ready_ leave it in the history, and the drain at the
    // end takes it. No lock is held across create_datareader: Fast DDS calls the listener with
    // its reader's mutex held, and enabling the reader takes that mutex (a monitor joining a
    // running system deadlocked that way).
    reader_ = subscriber_->create_datareader_with_profile(t, prof, this, mask);
    if (!reader_)
      throw DdsError("create reader for " + topic_name + " with profile '" + prof + "' failed");
    eprosima::fastdds::dds::DataReaderQos deadline_qos;
    if (subscriber_->get_datareader_qos_from_profile("deadline." + prof, deadline_qos) ==
        ReturnCode_t::RETCODE_OK)
      gap_.setPeriod(deadline_qos.deadline().period.to_ns());
    if (delivery_ == Delivery::Mailbox)
      box_.resize(static_cast<std::size_t>(std::max(1, historyDepth())));
    if (delivery_ == Delivery::WaitSet) {
      waitset_ = std::make_unique<eprosima::fastdds::dds::WaitSet>();
      auto& cond = reader_->get_statuscondition();
      cond.set_enabled_statuses(eprosima::fastdds::dds::StatusMask::data_available());
      waitset_->attach_condition(cond);
    }
    ready_ = true;
    // What arrived meanwhile (a transient-local description may never be followed by another
    // sample). Not for Callback: the owner's callback must not run before its constructor ends;
    // a stream's next sample brings the waiting ones with it.
    if (delivery_ == Delivery::Mailbox) notifyData();
  }

  static Guid guidOf(const eprosima::fastrtps::rtps::InstanceHandle_t& h) {
    Guid g;
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = h.value[i];
    return g;
  }
  /// The pin's verdict on a sample (caller: the mutex is not held).
  bool admit(const eprosima::fastdds::dds::SampleInfo& info) {
    std::lock_guard<std::mutex> lock(mutex_);
    return pin_->accept(guidOf(info.publication_handle), steadyNs()) == Verdict::Accepted;
  }

  void on_data_available(eprosima::fastdds::dds::DataReader*) override { notifyData(); }
  /// One drainer at a time, never blocking: the thread that raises notifications_ from zero
  /// drains; a notification meanwhile (the constructor's drain, a second receive thread) only
  /// counts, and the drainer goes round once more. A notifier that blocked on a lock here would
  /// hold Fast DDS's reader mutex while it waits.
  void notifyData() {
    if (notifications_.fetch_add(1) != 0) return;
    int seen = 1;
    do {
      if (ready_ && !closing_) receive();
      seen = notifications_.fetch_sub(seen) - seen;
    } while (seen > 0);
  }
  void receive() {
    if (delivery_ == Delivery::Direct) {
      wake();
      return;
    }
    // Mailbox and Callback: the receive thread takes everything, filters by writer, keeps the
    // legitimate samples.
    eprosima::fastdds::dds::SampleInfo info;
    bool any = false;
    while (reader_->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (delivery_ == Delivery::Callback) {
        if (!admit(info)) continue;
        ++received_;
        gap_.observe(steadyNs());
        callback_(scratch_);
        continue;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (pin_->accept(guidOf(info.publication_handle), steadyNs()) != Verdict::Accepted) continue;
      gap_.observe(steadyNs());
      // Keep last box_.size(): the oldest is overwritten when the owner has not taken it.
      const std::size_t tail = (box_head_ + box_count_) % box_.size();
      box_[tail] = scratch_;
      if (box_count_ < box_.size())
        ++box_count_;
      else
        box_head_ = (box_head_ + 1) % box_.size();
      data_flag_ = any = true;
    }
    if (any) cv_.notify_all();
  }
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    const Guid writer = guidOf(s.last_publication_handle);
    Participant::Prefix prefix;
    std::copy(writer.begin(), writer.begin() + 12, prefix.begin());
    // Before the reader's mutex (the name observer takes the participant's lock, then ours).
    const std::string name = pin_ ? participant_.participantName(prefix) : std::string();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      matched_ = s.current_count;
      if (pin_) {
        if (s.current_count_change > 0)
          pin_->matched(writer, name);
        else if (s.current_count_change < 0)
          pin_->unmatched(writer);
      }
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
  eprosima::fastdds::dds::Subscriber* subscriber_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  latency::GapDeadline gap_;
  std::optional<WriterPin> pin_;
  Delivery delivery_;
  Callback callback_;
  int observer_ = -1;
  std::atomic<bool> ready_{false}, closing_{false};
  /// Notifications not yet drained (notifyData): non-zero while a drain runs.
  std::atomic<int> notifications_{0};
  T scratch_{};         ///< the receive thread's sample (Mailbox, Callback)
  std::vector<T> box_;  ///< Mailbox: ring of the legitimate samples
  std::size_t box_head_ = 0, box_count_ = 0;
  std::unique_ptr<eprosima::fastdds::dds::WaitSet> waitset_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> deadline_missed_{0}, received_{0}, lost_{0};
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool data_flag_ = false;
};

}  // namespace tauguard::dds

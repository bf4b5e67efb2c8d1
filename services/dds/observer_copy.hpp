#pragma once
/// \file
/// The observers' copies of the control streams (issue 15; docs/dds.md, "Observers").
///
/// Every reader of a loop's writer costs the loop: Fast DDS sends each sample to each matched
/// reader from the writer's thread, one UDP datagram per reader, before the loop goes on
/// (measured: 9-23 µs per extra reader on the test machine, +15-22 % of the end-to-end p50 with
/// the viewer and a recorder). So the monitor, the viewer and the recorder do not read the loop's
/// writers. Each control process publishes a copy of its 1 kHz streams in the observers'
/// partition (participant.hpp), and the observers read there:
///   - the loop's thread copies the sample into a ring of fixed capacity (no allocation, no
///     system call, no wake-up; nothing at all while no observer is matched);
///   - a background thread, at normal priority and nice 10 whatever the process's scheduling,
///     wakes every `period` (or sooner, when the ring is half full: the one wake-up the loop's
///     thread ever makes, and only for a loop faster than the ring's half per period, e.g. a
///     lockstep run), and writes what the ring holds, each copy with its original's source
///     timestamp;
///   - a full ring drops the new copy and counts it (dropped()): the loop never waits for an
///     observer.
/// An observer thus sees every sample the loop wrote, up to `period` later, with the loop's own
/// timestamps; the recording is of the copies, not of the control traffic itself.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "endpoints.hpp"

namespace tauguard::dds {

/// The streams the control processes copy to the observers: joint_state, torque_command,
/// contact_pairs, controller_status (the 1 kHz ones). Observers read these in the observers'
/// partition, every other topic (descriptions, latency_report, obstacles, task_target) where it
/// is written.
bool observedStream(const std::string& topic);

/// The observers' sizing: how often the copies are written and how many the ring holds.
struct ObserverCopyLimits {
  std::chrono::milliseconds period{10};
  std::size_t capacity = 256;  ///< 256 ms of a 1 kHz stream; the copy thread is woken at half
  /// The copies are written no sooner than this after the loop's newest write: in the loop's
  /// idle part of the cycle, after its round trip (the e2e p99 is ~200-300 µs at 1 kHz), not
  /// during it.
  std::chrono::microseconds quiet_after_write{300};
  /// The longest burst of copies written in one of those idle parts.
  std::chrono::microseconds burst_budget{200};
};

namespace detail {
/// The calling (copy) thread: SCHED_OTHER at nice 10, whatever it inherited (a SCHED_FIFO
/// control process's threads are SCHED_FIFO). Returns false if the kernel refused.
bool copyThreadScheduling();
}  // namespace detail

/// A control stream's copy for the observers: see the file's comment.
template <typename T, typename PubSubType>
class ObserverCopy {
 public:
  /// The copy of \p topic: a writer in the observers' partition with the profile
  /// "observer.<topic>", and its thread.
  ObserverCopy(Participant& p, const std::string& topic, ObserverCopyLimits limits = {})
      : writer_(p, topic, "observer." + topic, Partition::Observers),
        period_(limits.period),
        quiet_ns_(std::chrono::duration_cast<std::chrono::nanoseconds>(limits.quiet_after_write)
                      .count()),
        budget_ns_(std::chrono::duration_cast<std::chrono::nanoseconds>(limits.burst_budget)
                       .count()),
        ring_(limits.capacity) {
    if (limits.capacity < 2) throw DdsError("observer copy of " + topic + ": capacity below 2");
    thread_ = std::thread([this] { run(); });
  }
  ~ObserverCopy() {
    {
      std::lock_guard<std::mutex> lock(sleep_mutex_);
      stop_ = true;
    }
    sleep_cv_.notify_all();
    thread_.join();
  }
  ObserverCopy(const ObserverCopy&) = delete;
  ObserverCopy& operator=(const ObserverCopy&) = delete;

  /// The loop's thread, after its own write: a copy into the ring (the caller's writes are
  /// serialized among themselves; the copy thread never blocks this for more than that).
  void offer(const T& sample) {
    if (writer_.matched() == 0) return;
    std::lock_guard<std::mutex> lock(producer_);
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= ring_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    Slot& s = ring_[head % ring_.size()];
    s.sample = sample;
    s.source_ns = systemNs();
    const std::int64_t now = steadyNs();
    offer_interval_ns_.store(now - last_offer_ns_.load(std::memory_order_relaxed),
                             std::memory_order_relaxed);
    last_offer_ns_.store(now, std::memory_order_relaxed);
    head_.store(head + 1, std::memory_order_release);
    if (head + 1 - tail_.load(std::memory_order_relaxed) == ring_.size() / 2) {
      half_full_.store(true, std::memory_order_release);
      sleep_cv_.notify_one();  // not under the mutex: a wake-up missed waits out the period
    }
  }
  /// Copies written to the observers, and dropped for a full ring.
  std::uint64_t copied() const { return copied_.load(); }
  std::uint64_t dropped() const { return dropped_.load(); }
  /// Observers matched now.
  int observers() const { return writer_.matched(); }
  /// Waits until \p n observers match (tests); false on time-out.
  bool waitForObservers(int n, std::chrono::milliseconds timeout) {
    return writer_.waitForMatched(n, timeout);
  }

 private:
  struct Slot {
    T sample{};
    std::int64_t source_ns = 0;
  };
  void run() {
    detail::copyThreadScheduling();
    std::unique_lock<std::mutex> lock(sleep_mutex_);
    while (true) {
      sleep_cv_.wait_for(lock, period_, [&] { return stop_ || half_full_.load(); });
      const bool stopping = stop_;
      half_full_.store(false, std::memory_order_relaxed);
      lock.unlock();
      if (stopping) {
        drain(std::numeric_limits<std::int64_t>::max());
        return;
      }
      drainInTheLoopsIdleTime();
      lock.lock();
    }
  }
  /// Writes what the ring holds in windows out of the loop's way: each starts quiet_after_write
  /// after the loop's newest write and lasts at most burst_budget; what is left waits for the
  /// next cycle's window (the loop's next write is expected one write interval after its last).
  void drainInTheLoopsIdleTime() {
    std::int64_t previous_last = -1;
    while (!empty() && !stop_) {
      const std::int64_t last = last_offer_ns_.load(std::memory_order_relaxed);
      const std::int64_t interval =
          std::min<std::int64_t>(offer_interval_ns_.load(std::memory_order_relaxed),
                                 std::chrono::nanoseconds(period_).count());
      std::int64_t start = last + quiet_ns_;
      if (last == previous_last) start += interval;  // no write since the last window
      const std::int64_t now = steadyNs();
      // A loop that has not written for longer than its interval (paused, stopping) is not
      // waited for.
      if (now < start && start - now <= interval + quiet_ns_)
        std::this_thread::sleep_for(std::chrono::nanoseconds(start - now));
      drain(steadyNs() + budget_ns_);
      previous_last = last;
    }
  }
  bool empty() const {
    return tail_.load(std::memory_order_relaxed) == head_.load(std::memory_order_acquire);
  }
  /// Writes what the ring holds until \p until_ns (steady clock; the copy thread only): each
  /// slot is written from where it lies, then given back to the producer.
  void drain(std::int64_t until_ns) {
    std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    for (; tail != head; ++tail) {
      const Slot& s = ring_[tail % ring_.size()];
      if (writer_.write(s.sample, s.source_ns)) copied_.fetch_add(1, std::memory_order_relaxed);
      tail_.store(tail + 1, std::memory_order_release);
      if (steadyNs() >= until_ns) return;
    }
  }

  Writer<T, PubSubType> writer_;
  const std::chrono::milliseconds period_;
  const std::int64_t quiet_ns_, budget_ns_;
  std::atomic<std::int64_t> last_offer_ns_{0}, offer_interval_ns_{0};
  std::vector<Slot> ring_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::mutex producer_;
  std::atomic<std::uint64_t> copied_{0}, dropped_{0};
  std::mutex sleep_mutex_;
  std::condition_variable sleep_cv_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> half_full_{false};
  std::thread thread_;
};

/// A control stream's writer whose every sample is also offered to the observers' copy: the
/// loop's write, then the copy into the ring.
template <typename T, typename PubSubType>
class ObservedWriter {
 public:
  ObservedWriter(Participant& p, const std::string& topic, const std::string& profile = "",
                 ObserverCopyLimits limits = {})
      : writer_(p, topic, profile), copy_(p, topic, limits) {}
  bool write(const T& sample) {
    const bool ok = writer_.write(sample);
    copy_.offer(sample);
    return ok;
  }
  /// The loop's own readers (the control partition).
  int matched() const { return writer_.matched(); }
  bool waitForMatched(int n, std::chrono::milliseconds timeout) {
    return writer_.waitForMatched(n, timeout);
  }
  /// Every reader of the stream: the loop's own and the observers of its copy.
  int readers() const { return writer_.matched() + copy_.observers(); }
  std::uint64_t deadlineMissed() const { return writer_.deadlineMissed(); }
  ObserverCopy<T, PubSubType>& copy() { return copy_; }

 private:
  Writer<T, PubSubType> writer_;
  ObserverCopy<T, PubSubType> copy_;
};

}  // namespace tauguard::dds

// The observers' copies of the control streams (services/dds/observer_copy.hpp).
//  - Across two processes (DDS domain 173): a control process writes joint_state with its
//    copy; the observing process has a reader in each partition. The control writer matches
//    only the control reader (an observer adds no send to the loop), the copy only the
//    observer's, and the observer gets every sample, in order, with its original's source
//    timestamp.
//  - In one process (domain 174): the ring's bound (a full ring drops and counts, never waits),
//    nothing copied while no observer is matched, no allocation in offer(), and the copy
//    thread's scheduling (normal, nice 10) whatever the process's.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/dds/observer_copy.hpp"
#include "tests/support/alloc_counter.hpp"

namespace tauguard::dds {
namespace {

using namespace std::chrono_literals;
using JointStateReader = Reader<msg::JointState, msg::JointStatePubSubType>;
using JointStateCopy = ObserverCopy<msg::JointState, msg::JointStatePubSubType>;
using ObservedJointStates = ObservedWriter<msg::JointState, msg::JointStatePubSubType>;

constexpr int kSamples = 1000;

DdsOptions options(int domain) {
  DdsOptions o;
  o.domain_id = domain;
  o.profiles_file = std::string(TAUGUARD_SOURCE_DIR) + "/config/dds_profiles.xml";
  return o;
}

struct ChildReport {
  int control_matched = -1, observers = -1;
  long long dropped = -1;
  long long first_write_ns = 0, last_write_ns = 0;  ///< system clock around the writes
};

/// The control process: waits for one reader in each partition and for the observing process's
/// go (its readers matched too: \p go_fd), writes kSamples states at ~1 kHz, then reports its
/// writers' view on \p fd.
[[noreturn]] void controlProcess(int fd, int go_fd) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  ChildReport r;
  {
    Participant p(options(173), "sim_bridge");
    ObservedJointStates w(p, "joint_state");
    char go = 0;
    const bool ready = w.waitForMatched(1, 120s) && w.copy().waitForObservers(1, 120s) &&
                       ::read(go_fd, &go, 1) == 1;
    if (ready) {
      msg::JointState js;
      js.n(19);
      r.first_write_ns = systemNs();
      for (int k = 1; k <= kSamples; ++k) {
        js.header().seq(static_cast<std::uint64_t>(k));
        js.q()[0] = 0.001 * k;
        w.write(js);
        std::this_thread::sleep_for(1ms);
      }
      r.last_write_ns = systemNs();
      std::this_thread::sleep_for(200ms);  // the readers' matches are still there
      r.control_matched = w.matched();
      r.observers = w.copy().observers();
    }
    r.dropped = static_cast<long long>(w.copy().dropped());
    // ~ObservedWriter: the copy thread writes what the ring still holds, then ends.
  }
  const ssize_t n = ::write(fd, &r, sizeof r);
  std::_Exit(n == static_cast<ssize_t>(sizeof r) ? 0 : 4);
}

TEST(ObserverCopy, ObserversReadTheCopiesAndNeverMatchTheLoopsWriter) {
  int pipe_fd[2], go_fd[2];
  ASSERT_EQ(::pipe(pipe_fd), 0);
  ASSERT_EQ(::pipe(go_fd), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fd[0]);
    ::close(go_fd[1]);
    controlProcess(pipe_fd[1], go_fd[0]);
  }
  ::close(pipe_fd[1]);
  ::close(go_fd[0]);

  Participant p(options(173), "monitor");
  JointStateReader control(p, "joint_state", "recorder.joint_state");
  // The observer's side as the recorder reads it: a raw DataReader in the observers'
  // partition, for the source timestamps.
  namespace fdds = eprosima::fastdds::dds;
  auto* topic = p.topic("joint_state", fdds::TypeSupport(new msg::JointStatePubSubType()));
  fdds::DataReader* observer = p.subscriber(Partition::Observers)
                                   ->create_datareader_with_profile(topic, "recorder.joint_state");
  ASSERT_NE(observer, nullptr);
  // Both readers matched (a best-effort sample before the reader's match is lost): go.
  ASSERT_TRUE(control.waitForMatched(1, 120s));
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  fdds::SubscriptionMatchedStatus matched;
  while (observer->get_subscription_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
         matched.current_count < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_EQ(matched.current_count, 1);
  ASSERT_EQ(::write(go_fd[1], "g", 1), 1);

  ChildReport r;
  ASSERT_EQ(::read(pipe_fd[0], &r, sizeof r), static_cast<ssize_t>(sizeof r));
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "control process status "
                                                             << status;
  ASSERT_GT(r.first_write_ns, 0) << "the control process never matched both readers in 120 s";

  // The control writer saw one reader (the control one) and the copy one (the observer's),
  // though both readers are of joint_state in one participant.
  EXPECT_EQ(r.control_matched, 1);
  EXPECT_EQ(r.observers, 1);
  EXPECT_EQ(r.dropped, 0);

  // Every copy reached the observer, in order, with the time its original was written.
  std::this_thread::sleep_for(500ms);  // the last datagrams (already sent) are taken below
  std::vector<std::uint64_t> seqs;
  msg::JointState js;
  fdds::SampleInfo info;
  long long previous_ns = 0;
  bool stamps_in_write_window = true, stamps_monotonic = true;
  while (observer->take_next_sample(&js, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    seqs.push_back(js.header().seq());
    const long long ns = info.source_timestamp.to_ns();
    stamps_in_write_window = stamps_in_write_window && ns >= r.first_write_ns &&
                             ns <= r.last_write_ns;
    stamps_monotonic = stamps_monotonic && ns >= previous_ns;
    previous_ns = ns;
  }
  ASSERT_EQ(seqs.size(), static_cast<std::size_t>(kSamples));
  for (int k = 0; k < kSamples; ++k) ASSERT_EQ(seqs[static_cast<std::size_t>(k)], k + 1u);
  EXPECT_TRUE(stamps_in_write_window) << "a copy's source timestamp is not its write's";
  EXPECT_TRUE(stamps_monotonic);
  // The control reader got the loop's own samples (best effort: most of them).
  long control_count = 0;
  while (control.take(js)) ++control_count;
  EXPECT_GT(control_count, kSamples / 2);
  p.subscriber(Partition::Observers)->delete_datareader(observer);
}

TEST(ObserverCopy, AFullRingDropsAndCountsWithoutWaiting) {
  Participant control(options(174), "sim_bridge"), observing(options(174), "monitor");
  JointStateReader observer(observing, "joint_state", "recorder.joint_state",
                            Partition::Observers);
  // A period of a minute: nothing is written while the ten are offered.
  auto copy = std::make_unique<JointStateCopy>(
      control, "joint_state", ObserverCopyLimits{std::chrono::milliseconds(60'000), 4});
  ASSERT_TRUE(copy->waitForObservers(1, 60s));
  ASSERT_TRUE(observer.waitForMatched(1, 60s));
  msg::JointState js;
  js.n(19);
  for (int k = 1; k <= 10; ++k) {
    js.header().seq(static_cast<std::uint64_t>(k));
    copy->offer(js);
  }
  EXPECT_EQ(copy->dropped(), 6u);
  EXPECT_EQ(copy->copied(), 0u);
  copy.reset();  // the stop's drain writes what the ring holds: the first four
  std::vector<std::uint64_t> seqs;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (seqs.size() < 4 && std::chrono::steady_clock::now() < deadline) {
    observer.waitForData(100ms);
    while (observer.take(js)) seqs.push_back(js.header().seq());
  }
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{1, 2, 3, 4}));
}

TEST(ObserverCopy, NothingIsCopiedWithoutAnObserverAndOfferNeverAllocates) {
  Participant control(options(174), "sim_bridge");
  JointStateCopy copy(control, "joint_state", ObserverCopyLimits{std::chrono::milliseconds(5), 8});
  msg::JointState js;
  js.n(19);
  for (int k = 0; k < 100; ++k) copy.offer(js);
  EXPECT_EQ(copy.copied(), 0u);
  EXPECT_EQ(copy.dropped(), 0u);

  Participant observing(options(174), "monitor");
  JointStateReader observer(observing, "joint_state", "recorder.joint_state",
                            Partition::Observers);
  ASSERT_TRUE(copy.waitForObservers(1, 60s));
  ASSERT_TRUE(observer.waitForMatched(1, 60s));
  test::AllocationCounter::start();
  for (int k = 1; k <= 6; ++k) {
    js.header().seq(static_cast<std::uint64_t>(k));
    copy.offer(js);
  }
  const long allocations = test::AllocationCounter::stop();
  EXPECT_EQ(allocations, 0);
  std::vector<std::uint64_t> seqs;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (seqs.size() < 6 && std::chrono::steady_clock::now() < deadline) {
    observer.waitForData(100ms);
    while (observer.take(js)) seqs.push_back(js.header().seq());
  }
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6}));
}

TEST(ObserverCopy, TheCopyThreadLeavesARealTimeProcesssSchedulingForNormalAtNice10) {
  // As in a control process run with --rt-priority: a SCHED_FIFO thread starts the copy thread.
  int policy = -1, nice_value = -100;
  bool fifo = false;
  std::thread t([&] {
    sched_param rt{};
    rt.sched_priority = 10;
    fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &rt) == 0;
    if (!fifo) return;
    detail::copyThreadScheduling();
    sched_param now{};
    pthread_getschedparam(pthread_self(), &policy, &now);
    nice_value = getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)));
  });
  t.join();
  if (!fifo) GTEST_SKIP() << "SCHED_FIFO not permitted here (needs CAP_SYS_NICE)";
  EXPECT_EQ(policy, SCHED_OTHER);
  EXPECT_EQ(nice_value, 10);
}

}  // namespace
}  // namespace tauguard::dds

// dds::Reader made and destroyed while its topic's samples keep arriving (DDS domain 118): a
// writer in another process publishes joint_state at full speed, and this process makes and
// destroys readers of every delivery mode, many times over. Fast DDS calls a reader's listener
// with the reader's mutex held and takes that mutex while it enables a new reader, so a Reader
// that held its own lock across create_datareader deadlocked here (a monitor joining a running
// system hung that way). Each reader must also receive samples once made, and a Mailbox reader
// takes what reached it while it was being made.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/dds/endpoints.hpp"

namespace tauguard::dds {
namespace {

using namespace std::chrono_literals;
using JointStateReader = Reader<msg::JointState, msg::JointStatePubSubType>;
using JointStateWriter = Writer<msg::JointState, msg::JointStatePubSubType>;

constexpr int kDomain = 118;
constexpr int kRounds = 60;

DdsOptions options() {
  DdsOptions o;
  o.domain_id = kDomain;
  o.profiles_file = std::string(TAUGUARD_SOURCE_DIR) + "/config/dds_profiles.xml";
  return o;
}

/// The writer process: publishes joint_state as fast as it can until killed (or its parent
/// dies: a test killed by ctest's time-out leaves no writer behind).
[[noreturn]] void publishForever() {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  Participant p(options(), "sim_bridge");
  JointStateWriter w(p, "joint_state");
  msg::JointState js;
  js.n(19);
  for (std::uint64_t seq = 1;; ++seq) {
    js.header().seq(seq);
    w.write(js);
    std::this_thread::sleep_for(200us);
  }
}

class ReaderLifecycle : public ::testing::Test {
 protected:
  void SetUp() override {
    writer_ = ::fork();
    ASSERT_GE(writer_, 0);
    if (writer_ == 0) publishForever();
  }
  void TearDown() override {
    if (writer_ > 0) {
      ::kill(writer_, SIGKILL);
      ::waitpid(writer_, nullptr, 0);
    }
  }
  pid_t writer_ = -1;
};

TEST_F(ReaderLifecycle, ReadersMadeWhileSamplesArriveNeverDeadlockAndReceive) {
  // A deadlock cannot be asserted on from the deadlocked thread: a watchdog ends the test
  // process (a failure ctest reports) if one round takes more than two minutes.
  std::atomic<int> round{0};
  std::atomic<bool> done{false};
  std::thread watchdog([&] {
    int seen = -1;
    auto since = std::chrono::steady_clock::now();
    while (!done) {
      std::this_thread::sleep_for(100ms);
      if (round != seen) {
        seen = round;
        since = std::chrono::steady_clock::now();
      } else if (std::chrono::steady_clock::now() - since > 120s) {
        std::fprintf(stderr, "round %d of making a Reader has not ended in 120 s: deadlock\n",
                     seen);
        std::_Exit(3);
      }
    }
  });
  Participant p(options(), "monitor");
  int received_rounds = 0;
  for (int r = 0; r < kRounds; ++r, ++round) {
    std::uint64_t callbacks = 0;
    JointStateReader direct(p, "joint_state", "monitor.joint_state");
    JointStateReader mailbox(p, "joint_state", "", controlStreamPin(options(), "joint_state"),
                             Delivery::Mailbox);
    JointStateReader callback(p, "joint_state", "", controlStreamPin(options(), "joint_state"),
                              Delivery::Callback, [&](const msg::JointState&) { ++callbacks; });
    // Every mode receives, once matched (generous: a loaded machine).
    msg::JointState js;
    bool d = false, m = false;
    const auto until = std::chrono::steady_clock::now() + 60s;
    while ((!d || !m || callbacks == 0) && std::chrono::steady_clock::now() < until) {
      d = d || direct.take(js);
      m = m || mailbox.take(js);
      std::this_thread::sleep_for(1ms);
    }
    received_rounds += d && m && callbacks > 0;
  }
  done = true;
  watchdog.join();
  EXPECT_EQ(received_rounds, kRounds) << "some readers received nothing in 60 s";
}

}  // namespace
}  // namespace tauguard::dds

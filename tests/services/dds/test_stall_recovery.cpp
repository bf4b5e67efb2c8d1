// dds::Recreatable (services/dds/stall_recovery.hpp): a participant whose peers do not match
// within the bound is destroyed and made anew, reported and counted; the old one is gone
// before the new one exists; time and attempts are bounded. The participant here is a stand-in
// whose "matched" the test scripts; the real-DDS recovery is in tests/apps/security.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "services/dds/stall_recovery.hpp"

namespace tauguard::dds {
namespace {

using namespace std::chrono_literals;

struct FakeParticipant {
  FakeParticipant(int n, int& live) : attempt(n), alive(live) { ++alive; }
  ~FakeParticipant() { --alive; }
  int attempt;
  int& alive;
};

struct Harness {
  int alive = 0;
  int max_alive = 0;
  std::vector<int> made;
  std::vector<std::string> reports;
  Recreatable<FakeParticipant> make(StallPolicy policy) {
    return Recreatable<FakeParticipant>(
        "fake",
        [this](int attempt) {
          made.push_back(attempt);
          auto p = std::make_unique<FakeParticipant>(attempt, alive);
          max_alive = std::max(max_alive, alive);
          return p;
        },
        policy, [this](const std::string& line) { reports.push_back(line); });
  }
};

TEST(StallRecovery, FirstMatchNeedsNoRecreation) {
  Harness h;
  auto r = h.make({5ms, 4});
  EXPECT_TRUE(r.waitMatched(
      "peer", [](FakeParticipant&, std::chrono::milliseconds) { return true; }, 1s));
  EXPECT_EQ(r.recreations(), 0);
  EXPECT_EQ(h.made, std::vector<int>({1}));
  EXPECT_TRUE(h.reports.empty());
}

TEST(StallRecovery, StalledParticipantsAreRecreatedUntilOneMatches) {
  Harness h;
  auto r = h.make({5ms, 4});
  std::vector<std::chrono::milliseconds> waits;
  // Participants 1 and 2 stall (never match); the third matches.
  EXPECT_TRUE(r.waitMatched(
      "the bridge's joint_state writer",
      [&](FakeParticipant& p, std::chrono::milliseconds wait) {
        waits.push_back(wait);
        return p.attempt == 3;
      },
      10s));
  EXPECT_EQ(r.recreations(), 2);
  EXPECT_EQ(r.get().attempt, 3);
  EXPECT_EQ(h.made, std::vector<int>({1, 2, 3}));
  EXPECT_EQ(h.alive, 1);
  EXPECT_EQ(h.max_alive, 1) << "the stalled participant must be gone before the next exists";
  for (const auto w : waits) EXPECT_EQ(w, 5ms) << "each attempt waits the policy's bound";
  ASSERT_EQ(h.reports.size(), 2u);
  EXPECT_NE(h.reports[0].find("fake: the bridge's joint_state writer not matched"),
            std::string::npos)
      << h.reports[0];
  EXPECT_NE(h.reports[0].find("participant recreated, attempt 2 of 4"), std::string::npos)
      << h.reports[0];
  EXPECT_NE(h.reports[1].find("attempt 3 of 4"), std::string::npos) << h.reports[1];
}

TEST(StallRecovery, GivesUpAfterTheAttempts) {
  Harness h;
  auto r = h.make({2ms, 3});
  EXPECT_FALSE(r.waitMatched(
      "peer", [](FakeParticipant&, std::chrono::milliseconds) { return false; }, 10s));
  EXPECT_EQ(h.made, std::vector<int>({1, 2, 3}));
  ASSERT_EQ(h.reports.size(), 3u);
  EXPECT_NE(h.reports.back().find("on attempt 3 of 3: giving up"), std::string::npos)
      << h.reports.back();
  // The attempts are the participant's life: a later wait does not recreate again.
  EXPECT_FALSE(r.waitMatched(
      "peer", [](FakeParticipant&, std::chrono::milliseconds) { return false; }, 10s));
  EXPECT_EQ(h.made.size(), 3u);
}

TEST(StallRecovery, RecreatedOnDemandWithinTheSameAttempts) {
  // The monitor's use: it watches the reports itself and asks for a new participant.
  Harness h;
  auto r = h.make({5ms, 3});
  EXPECT_TRUE(r.recreate("collision_server's latency_report", 30000ms));
  EXPECT_TRUE(r.recreate("collision_server's latency_report", 30000ms));
  EXPECT_EQ(h.made, std::vector<int>({1, 2, 3}));
  EXPECT_EQ(h.max_alive, 1) << "the old participant must be gone before the next exists";
  EXPECT_EQ(r.recreations(), 2);
  EXPECT_FALSE(r.recreate("collision_server's latency_report", 30000ms));
  EXPECT_EQ(h.made.size(), 3u) << "no participant beyond the policy's attempts";
  ASSERT_EQ(h.reports.size(), 3u);
  EXPECT_NE(h.reports[0].find("fake: collision_server's latency_report not matched within 30.0 s"),
            std::string::npos)
      << h.reports[0];
  EXPECT_NE(h.reports[1].find("participant recreated, attempt 3 of 3"), std::string::npos)
      << h.reports[1];
  EXPECT_NE(h.reports[2].find("on attempt 3 of 3: giving up"), std::string::npos)
      << h.reports[2];
}

TEST(StallRecovery, TheTimeoutBoundsTheWholeWait) {
  Harness h;
  auto r = h.make({1000ms, 100});
  std::vector<std::chrono::milliseconds> waits;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(r.waitMatched(
      "peer",
      [&](FakeParticipant&, std::chrono::milliseconds wait) {
        waits.push_back(wait);
        std::this_thread::sleep_for(wait);  // a stall: the whole wait passes unmatched
        return false;
      },
      30ms));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1000ms);
  ASSERT_FALSE(waits.empty());
  EXPECT_LE(waits.front(), 30ms) << "an attempt's wait is cut to the time left";
}

TEST(StallRecovery, PolicyIsChecked) {
  Harness h;
  EXPECT_THROW(h.make({0ms, 3}), DdsError);
  EXPECT_THROW(h.make({5ms, 0}), DdsError);
}

}  // namespace
}  // namespace tauguard::dds

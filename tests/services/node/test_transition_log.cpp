// ThrottledTransitions: a change is logged at once, then at most one line per interval that
// counts the changes it stands for; a change and its return within the interval are not lost.
#include <gtest/gtest.h>

#include "services/node/transition_log.hpp"
#include "tests/support/alloc_counter.hpp"

namespace tauguard::node {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

TEST(ThrottledTransitions, AFirstChangeIsLoggedAtOnceAndASteadyStateNever) {
  ThrottledTransitions t(kSecond);
  EXPECT_FALSE(t.update(0, 0));  // as initial: nothing to say
  EXPECT_FALSE(t.update(0, 5 * kSecond));
  ASSERT_TRUE(t.update(1, 5 * kSecond + 1));
  EXPECT_EQ(t.previous(), 0);
  EXPECT_EQ(t.current(), 1);
  EXPECT_EQ(t.changes(), 1u);
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(t.update(1, 6 * kSecond + k * kSecond));
}

TEST(ThrottledTransitions, AFlickerAtTheControlRateGivesOneLinePerInterval) {
  ThrottledTransitions t(kSecond);
  int lines = 0;
  std::uint64_t covered = 0;
  // 3 s of a fault present every other 1 ms cycle: 3000 changes.
  for (std::int64_t k = 1; k <= 3000; ++k) {
    if (t.update(static_cast<std::uint8_t>(k % 2), k * 1'000'000)) {
      ++lines;
      covered += t.changes();
    }
  }
  EXPECT_EQ(lines, 3);  // at 1 ms, 1001 ms, 2001 ms
  // The end: the state settles at 0; the line for the changes not yet logged comes once due.
  bool settled = false;
  for (std::int64_t k = 3001; k <= 4500 && !settled; ++k)
    if (t.update(0, k * 1'000'000)) {
      settled = true;
      covered += t.changes();
      EXPECT_EQ(t.current(), 0);
    }
  EXPECT_TRUE(settled);
  EXPECT_EQ(covered, 3000u);  // every change is in some line (the last 999 in the line at 3001 ms)
}

TEST(ThrottledTransitions, AChangeAndItsReturnWithinTheIntervalAreStillLogged) {
  ThrottledTransitions t(kSecond);
  ASSERT_TRUE(t.update(2, 0));
  ASSERT_TRUE(t.update(0, kSecond));        // cleared: logged (the interval has passed)
  EXPECT_FALSE(t.update(2, kSecond + 10));  // a fault of 1 cycle, within the interval
  EXPECT_FALSE(t.update(0, kSecond + 11));
  ASSERT_TRUE(t.update(0, 2 * kSecond));  // due: the same state as logged, but 2 changes happened
  EXPECT_EQ(t.previous(), 0);
  EXPECT_EQ(t.current(), 0);
  EXPECT_EQ(t.changes(), 2u);
}

TEST(ThrottledTransitions, UpdateAllocatesNothing) {
  ThrottledTransitions t(kSecond);
  test::AllocationCounter::start();
  for (std::int64_t k = 0; k < 1000; ++k) t.update(static_cast<std::uint8_t>(k % 3), k * 1'000'000);
  EXPECT_EQ(test::AllocationCounter::stop(), 0);
}

}  // namespace
}  // namespace tauguard::node

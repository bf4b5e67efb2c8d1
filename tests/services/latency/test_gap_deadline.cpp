// The application's deadline check (services/latency/gap_deadline.hpp): as many misses as Fast
// DDS's deadline timer would fire in a gap (one per elapsed period), none within the period.
#include <gtest/gtest.h>

#include "services/latency/gap_deadline.hpp"

namespace tauguard::latency {
namespace {

TEST(GapDeadline, CountsElapsedPeriodsInAGap) {
  GapDeadline d(3'000'000);
  d.observe(1'000'000);  // the first sample: nothing before it to miss
  EXPECT_EQ(d.missed(), 0u);
  for (std::int64_t t = 2'000'000; t <= 100'000'000; t += 1'000'000) d.observe(t);  // 1 kHz
  EXPECT_EQ(d.missed(), 0u);
  d.observe(103'000'000);  // exactly one period: not missed
  EXPECT_EQ(d.missed(), 0u);
  d.observe(106'000'001);  // just over one period: the timer fired once
  EXPECT_EQ(d.missed(), 1u);
  d.observe(116'000'001);  // 10 ms: fired at 3, 6 and 9 ms
  EXPECT_EQ(d.missed(), 4u);
}

TEST(GapDeadline, NoPeriodCountsNothing) {
  GapDeadline d;
  d.observe(0);
  d.observe(1'000'000'000);
  EXPECT_EQ(d.missed(), 0u);
}

}  // namespace
}  // namespace tauguard::latency

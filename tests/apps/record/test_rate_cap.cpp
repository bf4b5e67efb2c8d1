// RateCap (apps/record/rate_cap.hpp), against a direct count: a 1 kHz stream with jitter capped at
// 100 Hz keeps the mean rate (never above the cap, n taken span >= (n - 1.25) / rate); a source
// at the cap's own rate with jitter is not thinned; rate 0 takes all; a clock step back restarts.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "apps/record/rate_cap.hpp"

namespace {

using tauguard::record::RateCap;
constexpr std::uint64_t kMs = 1000000;

TEST(RateCap, ThinsAFastStreamToTheCapOnAverage) {
  RateCap cap(100);
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::uint64_t> jitter(0, 300000);  // 0-0.3 ms
  std::vector<std::uint64_t> taken;
  for (std::uint64_t k = 0; k < 10000; ++k) {  // 10 s at 1 kHz
    const std::uint64_t t = 5000 * kMs + k * kMs + jitter(rng);
    if (cap.take(t)) taken.push_back(t);
  }
  const double span_s = static_cast<double>(taken.back() - taken.front()) * 1e-9;
  EXPECT_LE((static_cast<double>(taken.size()) - 1.25) / span_s, 100.0);
  EXPECT_GE(taken.size(), 990u);  // 100 Hz of 10 s, less at most a slot's jitter
  EXPECT_LE(taken.size(), 1001u);
}

TEST(RateCap, ASourceAtTheCapsRateIsNotThinned) {
  RateCap cap(30);
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::uint64_t> jitter(0, 8 * kMs);  // < a quarter of 33 ms
  int taken = 0;
  const std::uint64_t gap = 1000000000ull / 30;
  for (std::uint64_t k = 0; k < 300; ++k) taken += cap.take(k * gap + jitter(rng)) ? 1 : 0;
  EXPECT_EQ(taken, 300);
}

TEST(RateCap, ZeroTakesEverySample) {
  RateCap cap(0);
  for (std::uint64_t k = 0; k < 100; ++k) EXPECT_TRUE(cap.take(k));
  EXPECT_EQ(cap.earliest(), 0u);
}

TEST(RateCap, AClockStepBackRestartsTheSchedule) {
  RateCap cap(10);
  for (std::uint64_t k = 0; k < 50; ++k) cap.take(100000 * kMs + k * 100 * kMs);
  // The source's clock is now 50 s earlier: the next sample is taken, not held for 50 s.
  EXPECT_TRUE(cap.take(55000 * kMs));
  EXPECT_FALSE(cap.take(55000 * kMs + 10 * kMs));
  EXPECT_TRUE(cap.take(55000 * kMs + 100 * kMs));
}

}  // namespace

// Sec. III-G, Figs. 10-12: planar 3-link arm, shaped vs classical projection.
#include <gtest/gtest.h>

#include <cstdio>

#include "apps/experiments/planar3.hpp"

using namespace tauguard::experiments;

class ExperimentPlanar3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { data_ = new Planar3Data(computePlanar3()); }
  static void TearDownTestSuite() { delete data_; }
  static Planar3Data* data_;
};
Planar3Data* ExperimentPlanar3::data_ = nullptr;

TEST_F(ExperimentPlanar3, TransitionParameters) {
  EXPECT_NEAR(data_->z2 - data_->z1, 1.5 / 30.0, 1e-12);  // N'max = 30
  EXPECT_DOUBLE_EQ(data_->z2, data_->params.m0);          // the primary task starts at z2 = m0
}

TEST_F(ExperimentPlanar3, ShapedRunCrossesTheTransitionSeveralTimesAndSettlesBelowZ2) {
  const auto& s = data_->shaped;
  EXPECT_GE(s.entries, 2);
  EXPECT_GT(s.full_steps, 0);       // fully activated at least once (Fig. 11's shaded interval)
  EXPECT_LT(s.final_z, data_->z2);  // "z is a little lower than z2" (Fig. 10)
  EXPECT_GT(s.final_z, data_->z1);
}

TEST_F(ExperimentPlanar3, ClassicalJumpsAtEveryActivationAndIsTenTimesRougher) {
  const auto& s = data_->shaped;
  const auto& c = data_->classical;
  EXPECT_GE(c.switches, 3);
  EXPECT_GT(c.jump_events, 0);
  EXPECT_GE(c.min_jump_ratio, 3.0);                  // every switch stands out of its neighbourhood
  EXPECT_GE(c.max_cmd_step, 10.0 * s.max_cmd_step);  // issue 6: >= 10x
  // The paper's times (first activation at 1.8 s; docs/experiments.md compares them).
  std::printf("planar3: classical switches at");
  for (const double t : c.switch_times) std::printf(" %.3f", t);
  std::printf(" s; shaped switches at");
  for (const double t : s.switch_times) std::printf(" %.3f", t);
  std::printf(
      " s; entries %d, full activation %.3f s, final z %.5f (z1 %.3f, z2 %.3f), max step shaped "
      "%.4g classical %.4g Nm\n",
      s.entries, s.full_steps * data_->params.period, s.final_z, data_->z1, data_->z2,
      s.max_cmd_step, c.max_cmd_step);
}

TEST_F(ExperimentPlanar3, ShapedStaysWithinItsNPrimeMaxBound) {
  const auto& s = data_->shaped;
  EXPECT_LE(s.max_slope_ratio, 30.0 * (1 + 1e-6));
  EXPECT_GT(s.max_slope_ratio, 25.0);  // the bound is actually reached in the transition
  EXPECT_LE(s.max_shaping_rate, s.shaping_rate_bound);
  const Check ok = planar3SlopeCheck(s, 30.0);
  EXPECT_TRUE(ok.passed) << ok.detail;
  // The check fails on a jump of the activation: a step of 0.01 inside the transition, or the
  // classical run's hard switch.
  Planar3Run bad = s;
  std::size_t k = 0;
  while (k < bad.a.size() && !(bad.a[k] > 0.2 && bad.a[k] < 0.8)) ++k;
  ASSERT_LT(k, bad.a.size());
  bad.a[k] += 0.01;
  EXPECT_FALSE(planar3SlopeCheck(bad, 30.0).passed);
  EXPECT_FALSE(planar3SlopeCheck(data_->classical, 30.0).passed);
}

TEST_F(ExperimentPlanar3, NoLowerLevelTorqueAlongThePrimaryDirectionAtFullActivation) {
  const auto& s = data_->shaped;
  ASSERT_GT(s.full_steps, 0);
  EXPECT_GT(s.max_along_sec_full, 0.1);     // there is something to block ...
  EXPECT_LE(s.max_along_proj_full, 1e-12);  // ... and none of it passes (Fig. 11)
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.a[k] == 1.0) {
      ASSERT_LE(std::abs(s.along_proj[k]), 1e-12) << "t = " << s.t[k];
    }
}

TEST_F(ExperimentPlanar3, Deterministic) {
  const Planar3Data again = computePlanar3();
  EXPECT_EQ(again.shaped.max_cmd_step, data_->shaped.max_cmd_step);
  EXPECT_EQ(again.classical.switches, data_->classical.switches);
}

// Exp. #2 (Sec. VI, Table III #2, Figs. 13, 14) on justin19, in process.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "apps/experiments/humanoid.hpp"

using namespace tauguard::experiments;

class ExperimentExp2 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new Exp2Data(computeExp2());
    slow_ = new Exp2Data(computeExp2Slow());
  }
  static void TearDownTestSuite() {
    delete data_;
    delete slow_;
  }
  static Exp2Data* data_;
  static Exp2Data* slow_;  ///< the same path at peak 0.40 m/s (exp2_slow_scene.yaml)
};
Exp2Data* ExperimentExp2::data_ = nullptr;
Exp2Data* ExperimentExp2::slow_ = nullptr;

TEST_F(ExperimentExp2, RanTheWholeScene) {
  EXPECT_EQ(data_->run.cycles_seen, 6000);
  EXPECT_NEAR(data_->N_prime_max, 18.75, 1e-9);  // Table III: 18.8
}

TEST_F(ExperimentExp2, NoCollision) {
  EXPECT_GT(data_->min_hand_distance, 0.0);
  EXPECT_GT(data_->min_any_distance, 0.0);
  EXPECT_EQ(data_->mujoco_contacts, 0);
  EXPECT_GT(data_->max_activation, 0.05) << "the hand pair must enter the transition";
}

// Eq. (39) and the shaping's slope, cycle by cycle; each check fails on a perturbed run.
TEST_F(ExperimentExp2, ActivationSlopeHoldsEveryCycleAndFailsOnAStep) {
  const auto& d = *data_;
  const Check ok = exp2ActivationSlopeCheck(d);
  EXPECT_TRUE(ok.passed) << ok.detail;
  // A step of 0.01 in the activation at one cycle in the transition (what a hard switch does).
  Exp2Data bad = d;
  std::size_t k = 0;
  while (k < bad.a_hh.size() && !(bad.a_hh[k] > 0.1)) ++k;
  ASSERT_LT(k, bad.a_hh.size());
  bad.a_hh[k] += 0.01;
  const Check fails = exp2ActivationSlopeCheck(bad);
  EXPECT_FALSE(fails.passed) << fails.detail;
  // A pair entering range with a > 0 (an activation jump from nothing).
  Exp2Data enter = d;
  std::size_t e = 1;
  while (e < enter.z_law.size() &&
         !(std::isfinite(enter.z_law[e]) && !std::isfinite(enter.z_law[e - 1])))
    ++e;
  ASSERT_LT(e, enter.z_law.size()) << "the hand pair never enters the report";
  enter.a_hh[e] = 0.05;
  EXPECT_FALSE(exp2ActivationSlopeCheck(enter).passed);
}

TEST_F(ExperimentExp2, ShapingTermWithinEq39EveryCycleAndFailsWhenExceeded) {
  const auto& d = *data_;
  const Check ok = exp2ShapingTermCheck(d);
  EXPECT_TRUE(ok.passed) << ok.detail;
  Exp2Data bad = d;
  std::size_t k = 0;
  while (k < bad.shaping_term.size() && !(bad.shaping_term[k] > 0)) ++k;
  ASSERT_LT(k, bad.shaping_term.size());
  bad.shaping_term[k] = 1.01 * bad.shaping_bound[k] + 1e-6;
  EXPECT_FALSE(exp2ShapingTermCheck(bad).passed);
  // No cycle with a changing activation: the check has nothing to show and fails.
  Exp2Data flat = d;
  for (auto& v : flat.shaping_term)
    if (std::isfinite(v)) v = 0.0;
  EXPECT_FALSE(exp2ShapingTermCheck(flat).passed);
}

TEST_F(ExperimentExp2, RsecFollowsTheHandPairAloneAndFailsOtherwise) {
  const auto& d = *data_;
  const Check ok = exp2RsecCheck(d);
  EXPECT_TRUE(ok.passed) << ok.detail;
  EXPECT_GT(d.free_cycles, 500);
  EXPECT_LT(d.min_r_sec, 0.95)
      << "the projection must reduce the impedance while the pair is active";
  // A cycle where something else filtered the impedance by 1 %: detected.
  Exp2Data bad = d;
  std::size_t k = 0;
  while (k < bad.r_sec.size() && !(bad.r_sec[k] < 0.99)) ++k;
  ASSERT_LT(k, bad.r_sec.size());
  bad.r_sec[k] *= 0.99;
  EXPECT_FALSE(exp2RsecCheck(bad).passed);
  // A cycle with nothing active but r_sec != 1 (a projector that is not the identity at a = 0).
  Exp2Data free_bad = d;
  std::size_t f = 0;
  while (f < free_bad.r_sec.size() &&
         !(free_bad.a_hh[f] == 0.0 && free_bad.r_sec_expected[f] == 1.0))
    ++f;
  ASSERT_LT(f, free_bad.r_sec.size());
  free_bad.r_sec[f] = 1.0 - 1e-6;
  EXPECT_FALSE(exp2RsecCheck(free_bad).passed);
  // No dip at all (the projection never acted): fails too.
  Exp2Data no_dip = d;
  for (std::size_t i = 0; i < no_dip.r_sec.size(); ++i)
    no_dip.r_sec[i] = no_dip.r_sec_expected[i] = 1.0;
  EXPECT_FALSE(exp2RsecCheck(no_dip).passed);
}

// The paper's 60 Nm/s (Fig. 14), asserted where the impedance's own rate allows it (peak 0.40
// m/s); the default run (0.60 m/s) is the perturbed input on which the same check fails.
TEST_F(ExperimentExp2, PaperTorqueRateHoldsAtTheSlowerSpeedAndFailsAtTheFaster) {
  const auto& s = *slow_;
  EXPECT_EQ(s.run.cycles_seen, 8000);
  EXPECT_GT(s.min_hand_distance, 0.0);
  EXPECT_GT(s.max_activation, 0.05);
  for (const Check& c : {exp2ActivationSlopeCheck(s), exp2ShapingTermCheck(s), exp2RsecCheck(s)})
    EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
  const Check ok = exp2PaperTorqueRateCheck(s);
  EXPECT_TRUE(ok.passed) << ok.detail;
  // The perturbed input: the default run with its peak raised above 60 Nm/s. (Before issue 12
  // the default run itself, 0.60 m/s, gave 77 Nm/s; with the truncation shift relative to the
  // law's reach and n_p = 64 in the report it stays at 59 Nm/s, docs/collision.md.)
  Exp2Data faster = *data_;
  faster.peak_torque_rate = 63.0;
  const Check fails = exp2PaperTorqueRateCheck(faster);
  EXPECT_FALSE(fails.passed) << fails.detail;
  EXPECT_LT(s.peak_torque_rate_sec, 60.0);
}

// The verdict of the claim follows the numbers, and a verdict other than "reproduced" carries the
// measured reasons.
TEST_F(ExperimentExp2, PaperTorqueRateClaimHasAVerdictFromTheNumbers) {
  const auto& d = *data_;
  auto rateClaim = [&](const Exp2Data& x, const Exp2Data& slow) {
    for (const auto& c : exp2Claims(x, slow))
      if (c.claim.find("60 Nm/s") != std::string::npos) return c;
    return Claim{};
  };
  const Claim c = rateClaim(d, *slow_);
  ASSERT_FALSE(c.claim.empty());
  EXPECT_EQ(c.status,
            d.peak_torque_rate < 60.0 ? ClaimStatus::Reproduced : ClaimStatus::Approximated);
  if (c.status != ClaimStatus::Reproduced) {
    EXPECT_NE(c.why.find("own rate"), std::string::npos) << c.why;
    EXPECT_NE(c.why.find("Butterworth"), std::string::npos) << c.why;
  }
  Exp2Data low = d;
  low.peak_torque_rate = 59.0;
  EXPECT_EQ(rateClaim(low, *slow_).status, ClaimStatus::Reproduced);
  Exp2Data high = d, slow_high = *slow_;
  high.peak_torque_rate = 61.0;
  slow_high.peak_torque_rate = 61.0;
  EXPECT_EQ(rateClaim(high, slow_high).status, ClaimStatus::NotReproduced);
  EXPECT_FALSE(rateClaim(high, slow_high).why.empty());
  std::printf(
      "exp2: peak LP20 %.1f Nm/s (joint %d, t %.3f s), joints 1-3 %.1f, tau_sec own %.1f, while "
      "free %.1f, bw2 %.1f, lp10 %.1f; "
      "slow: %.1f (own %.1f)\n",
      d.peak_torque_rate, d.peak_torque_rate_joint, d.peak_torque_rate_t, d.peak_torque_rate_j123,
      d.peak_torque_rate_sec, d.peak_torque_rate_free, d.peak_torque_rate_bw2,
      d.peak_torque_rate_lp10, slow_->peak_torque_rate, slow_->peak_torque_rate_sec);
  for (int j = 0; j < 7; ++j)
    std::printf("  joint %d: proj %.1f Nm/s, sec %.1f Nm/s\n", j + 1,
                d.peak_rate_proj_joint[static_cast<std::size_t>(j)],
                d.peak_rate_sec_joint[static_cast<std::size_t>(j)]);
}

TEST_F(ExperimentExp2, TrackingRecoversAtTheEnd) {
  EXPECT_GT(data_->max_tracking_error, 0.02);    // the avoidance disturbs the impedance (Fig. 13)
  EXPECT_LT(data_->final_tracking_error, 0.01);  // back at the start, free again
}

// The output carries the checks and the claims with their verdicts (what `tauguard experiment
// exp2` prints and writes to JSON / report.md).
TEST(ExperimentExp2Output, ListsChecksAndClaimsWithVerdicts) {
  const ExperimentResult r = runExp2(OutputOptions{}, RunMode{});
  EXPECT_TRUE(r.passed());
  bool slow_check = false, rate_claim = false;
  for (const auto& c : r.checks)
    slow_check = slow_check || c.name.find("60 Nm/s") != std::string::npos;
  for (const auto& c : r.claims)
    rate_claim = rate_claim || c.claim.find("60 Nm/s") != std::string::npos;
  EXPECT_TRUE(slow_check);
  EXPECT_TRUE(rate_claim);
  printHuman(std::cout, r);
}

// Exp. #2 (Sec. VI, Table III #2, Figs. 13, 14) on justin19, in process.
#include <gtest/gtest.h>

#include "apps/experiments/humanoid.hpp"

using namespace tauguard::experiments;

class ExperimentExp2 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { data_ = new Exp2Data(computeExp2()); }
  static void TearDownTestSuite() { delete data_; }
  static Exp2Data* data_;
};
Exp2Data* ExperimentExp2::data_ = nullptr;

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

TEST_F(ExperimentExp2, TorqueRateWithinTheBoundOfEq39) {
  const auto& d = *data_;
  EXPECT_LE(d.max_shaping_term, d.N_prime_max * d.max_zdot * d.max_tau_along * (1 + 1e-9));
  EXPECT_LE(d.peak_torque_rate, d.torque_rate_bound);
  EXPECT_GT(d.peak_torque_rate, 0.0);
}

TEST_F(ExperimentExp2, RsecIsOneWhenNothingIsActive) {
  EXPECT_GT(data_->free_cycles, 500);
  EXPECT_LE(data_->max_r_sec_dev_free, 1e-6);
  EXPECT_LT(data_->min_r_sec, 0.95) << "the projection must reduce the impedance while the pair is active";
}

TEST_F(ExperimentExp2, TrackingRecoversAtTheEnd) {
  EXPECT_GT(data_->max_tracking_error, 0.02);   // the avoidance disturbs the impedance (Fig. 13)
  EXPECT_LT(data_->final_tracking_error, 0.01);  // back at the start, free again
}

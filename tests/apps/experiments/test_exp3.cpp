// Exp. #3 (Sec. VI, Table III #3, Figs. 16, 17) on justin19, in process: priority: project.
#include <gtest/gtest.h>

#include "apps/experiments/humanoid.hpp"

using namespace tauguard::experiments;

class ExperimentExp3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { data_ = new Exp3Data(computeExp3()); }
  static void TearDownTestSuite() { delete data_; }
  static Exp3Data* data_;
};
Exp3Data* ExperimentExp3::data_ = nullptr;

TEST_F(ExperimentExp3, NoCollision) {
  EXPECT_GT(data_->min_any_distance, 0.0);
  EXPECT_GT(data_->min_hand_distance, 0.0);
  EXPECT_EQ(data_->mujoco_contacts, 0);
}

TEST_F(ExperimentExp3, ImpedanceYields) {
  EXPECT_GT(data_->steady_error, 0.01);   // not zero: the target is infeasible
  EXPECT_LT(data_->steady_error, 0.25);   // less than the whole commanded displacement
  EXPECT_LT(data_->min_r_sec_hold, 0.9);  // the projection filters the impedance
  EXPECT_LT(data_->final_error, 0.01);    // back at the start pose
}

TEST_F(ExperimentExp3, ThreeLevelsInTheProjectOrderActivateContinuously) {
  EXPECT_EQ(data_->order_violations, 0);
  EXPECT_GT(data_->cycles_with_all_three, 0);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i + 1);
    EXPECT_GT(data_->max_activation[i], 0.0);
    EXPECT_LE(data_->max_step_ratio[i], data_->N_prime_max * (1 + 1e-9));
    EXPECT_LE(data_->max_activation_step[i], data_->activation_step_bound[i] * (1 + 1e-9));
  }
}

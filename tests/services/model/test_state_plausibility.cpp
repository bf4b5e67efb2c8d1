// model::StatePlausibility (issue 13 §3): joint states outside the URDF's limits by more than
// the margin, or changing faster than its velocity limits allow, are refused and counted; the
// references are the URDF's numbers (justin19's limits read back from the model).
#include <gtest/gtest.h>

#include <cmath>

#include "services/model/state_plausibility.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard::model {
namespace {

class StatePlausibilityTest : public ::testing::Test {
 protected:
  StatePlausibilityTest()
      : model_(loadUrdfFile(std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.urdf")) {
    // A joint with position and velocity limits to attack, and a mid-range posture.
    for (int k = 0; k < model_.nv; ++k) {
      const JointInfo& j = model_.joints[static_cast<std::size_t>(k)];
      if (joint_ < 0 && !j.continuous && j.velocity_limit > 0 && j.lower < j.upper) joint_ = k;
    }
    q_ = Eigen::VectorXd::Zero(model_.nv);
    for (int k = 0; k < model_.nv; ++k) {
      const JointInfo& j = model_.joints[static_cast<std::size_t>(k)];
      if (!j.continuous && j.lower < j.upper) q_[k] = 0.5 * (j.lower + j.upper);
    }
  }
  const JointInfo& joint() const { return model_.joints[static_cast<std::size_t>(joint_)]; }
  Model model_;
  int joint_ = -1;
  Eigen::VectorXd q_;
  static constexpr std::int64_t kMs = 1'000'000;
};

TEST_F(StatePlausibilityTest, PositionsBeyondTheLimitsByMoreThanTheMarginAreRefused) {
  ASSERT_GE(joint_, 0) << "justin19 has a limited joint";
  StatePlausibility p(model_);
  const double margin = p.options().position_margin;
  // Each test on a fresh session: the limits alone.
  std::uint64_t session = 1;
  auto at = [&](double value) {
    Eigen::VectorXd q = q_;
    q[joint_] = value;
    return p.check(session++, q.data(), 0, 0);
  };
  EXPECT_EQ(at(joint().upper), StateCheck::Ok);
  EXPECT_EQ(at(joint().upper + 0.99 * margin), StateCheck::Ok);
  EXPECT_EQ(at(joint().upper + 1.01 * margin), StateCheck::OutsideLimits);
  EXPECT_EQ(at(joint().lower - 0.99 * margin), StateCheck::Ok);
  EXPECT_EQ(at(joint().lower - 1.01 * margin), StateCheck::OutsideLimits);
  EXPECT_EQ(at(100.0), StateCheck::OutsideLimits);
  EXPECT_EQ(at(std::nan("")), StateCheck::OutsideLimits);
  EXPECT_EQ(p.outsideLimits(), 4u);
  EXPECT_EQ(p.tooFast(), 0u);
}

TEST_F(StatePlausibilityTest, JumpsFasterThanTheVelocityLimitAreRefused) {
  StatePlausibility p(model_);
  const double v = p.options().velocity_factor * joint().velocity_limit;
  const double jitter = p.options().jitter, eps = p.options().jump_margin;
  const double period = 1e-3;  // the bridge's: stamps and receptions 1 ms apart
  ASSERT_EQ(p.check(1, q_.data(), 0, 0), StateCheck::Ok);
  Eigen::VectorXd q = q_;
  // One period later: the allowed step is v (period + jitter) + margin.
  q[joint_] = q_[joint_] + 0.99 * (v * (period + jitter) + eps);
  EXPECT_EQ(p.check(1, q.data(), kMs, kMs), StateCheck::Ok);
  // The reference is now that state: a shifted q (0.2 rad, what a spoofer sends) one period on.
  Eigen::VectorXd shifted = q;
  shifted[joint_] += 0.2;
  EXPECT_EQ(p.check(1, shifted.data(), 2 * kMs, 2 * kMs), StateCheck::TooFast);
  // A stamp far ahead buys no time: the receiver's clock caps it.
  EXPECT_EQ(p.check(1, shifted.data(), 1000 * kMs, 2 * kMs), StateCheck::TooFast);
  // Nor does a receiver that was late, with the bridge's stamp one period on.
  EXPECT_EQ(p.check(1, shifted.data(), 2 * kMs, 1000 * kMs), StateCheck::TooFast);
  EXPECT_EQ(p.tooFast(), 3u);
  // The genuine next state passes, and 0.2 rad over enough time is a motion, not a jump.
  EXPECT_EQ(p.check(1, q.data(), 3 * kMs, 3 * kMs), StateCheck::Ok);
  const auto later = static_cast<std::int64_t>(std::ceil(0.2 / v * 1e9)) + 3 * kMs;
  EXPECT_EQ(p.check(1, shifted.data(), later, later), StateCheck::Ok);
  // A new session (a restarted bridge) has no reference yet.
  EXPECT_EQ(p.check(2, q_.data(), 0, later + kMs), StateCheck::Ok);
  EXPECT_EQ(p.tooFast(), 3u);
}

TEST_F(StatePlausibilityTest, OptionsAreChecked) {
  StatePlausibilityOptions o;
  o.jitter = -1;
  EXPECT_THROW(StatePlausibility(model_, o), std::invalid_argument);
  o = {};
  o.position_margin = -1;
  EXPECT_THROW(StatePlausibility(model_, o), std::invalid_argument);
}

}  // namespace
}  // namespace tauguard::model

// Exp. #2 as the real processes (sim_bridge --lockstep, collision_server, controller --lockstep)
// on DDS domain 221, recorded over DDS: the same checks as in process, and the same numbers.
#include <gtest/gtest.h>

#include "apps/experiments/humanoid.hpp"

using namespace tauguard::experiments;

TEST(ExperimentServices, Exp2MatchesInProcess) {
  Exp2Params p;
  p.mode.services = true;
  p.mode.domain = 221;
  p.mode.bin_dir = TAUGUARD_BINARY_DIR;
  p.mode.timeout_s = 150;
  const Exp2Data s = computeExp2(p);
  EXPECT_EQ(s.run.bridge_overruns, 0);
  EXPECT_LE(s.run.states_missing, 300);
  EXPECT_GE(s.run.commands_compared, 5400);
  EXPECT_EQ(s.run.commands_not_fresh, 0);
  EXPECT_LE(s.run.max_command_difference, 1e-9)
      << "the processes' commands differ from the law on their states";
  EXPECT_GT(s.min_hand_distance, 0.0);
  EXPECT_GT(s.min_any_distance, 0.0);
  EXPECT_TRUE(exp2ActivationSlopeCheck(s).passed) << exp2ActivationSlopeCheck(s).detail;
  EXPECT_TRUE(exp2ShapingTermCheck(s).passed) << exp2ShapingTermCheck(s).detail;
  EXPECT_TRUE(exp2RsecCheck(s).passed) << exp2RsecCheck(s).detail;
  EXPECT_GT(s.free_cycles, 0);
  // Lockstep is deterministic: the same run as in process.
  const Exp2Data i = computeExp2();
  EXPECT_NEAR(s.min_hand_distance, i.min_hand_distance, 1e-9);
  EXPECT_NEAR(s.max_tracking_error, i.max_tracking_error, 1e-9);
  EXPECT_NEAR(s.max_activation, i.max_activation, 1e-9);
  EXPECT_NEAR(s.peak_torque_rate, i.peak_torque_rate, 1e-6 * i.peak_torque_rate);
  std::printf(
      "exp2 services: %.1f s wall, %ld states missing, max command difference %.2e Nm; min hand "
      "distance %.6f (inproc %.6f)\n",
      s.run.wall_s, s.run.states_missing, s.run.max_command_difference, s.min_hand_distance,
      i.min_hand_distance);
}

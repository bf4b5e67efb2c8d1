// Issue 12 §2: the difference between the two lockstep forms on Exp. #1 and Exp. #2, in process
// (apps/experiments/lockstep_forms.hpp), bounded. The figures are in docs/collision.md
// ("Lockstep forms"); this test prints them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "apps/experiments/humanoid.hpp"
#include "apps/experiments/lockstep_forms.hpp"

namespace tauguard::experiments {
namespace {

void print(const char* name, const LockstepFormsDifference& d) {
  std::printf(
      "%s (%ld states, min distance %.4f m): closed loop |d| max %.2e RMS %.2e m, |tau| max %.3e "
      "RMS %.3e Nm; per state (pipelined vs same-state at the same q) |tau| max %.3e RMS %.3e "
      "Nm; without re-evaluation |tau| max %.3e RMS %.3e Nm, aged |d| max %.2e RMS %.2e m\n",
      name, d.steps, d.min_distance, d.closed_loop_distance.max, d.closed_loop_distance.rms,
      d.closed_loop_torque.max, d.closed_loop_torque.rms, d.per_state_torque.max,
      d.per_state_torque.rms, d.stale_torque.max, d.stale_torque.rms, d.stale_distance.max,
      d.stale_distance.rms);
}

/// What holds on both experiments: the pipelined form answers each state as the same-state form
/// would at that state up to the pairs entering the report a state late (at the reporting
/// distance, beyond the law's reach: no torque) and the truncation cutoff of the state before;
/// without the re-evaluation (aged points, normal and distance) the error is far larger.
void expectFormsClose(const LockstepFormsDifference& d, double closed_loop_distance,
                      double closed_loop_torque, double per_state_torque) {
  ASSERT_GT(d.steps, 1000);
  EXPECT_EQ(d.per_state_torque.samples, d.steps - 1);
  EXPECT_LE(d.closed_loop_distance.max, closed_loop_distance);
  EXPECT_LE(d.closed_loop_torque.max, closed_loop_torque);
  EXPECT_LE(d.per_state_torque.max, per_state_torque);
  EXPECT_GT(d.stale_distance.max, 0.0) << "the pairs never moved between two states";
  EXPECT_GT(d.stale_torque.rms, 10 * d.per_state_torque.rms)
      << "the re-evaluation should remove most of the aged pairs' error";
}

TEST(LockstepForms, Exp1PipelinedStaysCloseToSameState) {
  Exp1Params prm;
  const RunSpec spec = exp1Spec(prm, 0.7);  // Table I's zeta 0.7 run
  const LockstepFormsDifference d = compareLockstepForms(spec);
  std::filesystem::remove(spec.controller);  // the run's config with that zeta
  print("exp1 (zeta 0.7)", d);
  EXPECT_LT(d.min_distance, 0.15) << "the hands never entered the field: the test would not tell";
  expectFormsClose(d, 1e-3, 5.0, 1e-9);
}

TEST(LockstepForms, Exp2PipelinedStaysCloseToSameState) {
  RunSpec spec;
  spec.scene = experimentConfig("exp2_scene.yaml");
  spec.controller = experimentConfig("exp2.yaml");
  spec.duration = 6.0;
  const LockstepFormsDifference d = compareLockstepForms(spec);
  print("exp2", d);
  EXPECT_LT(d.min_distance, 0.13) << "no pair was activated: the test would not tell";
  expectFormsClose(d, 1e-3, 5.0, 1e-9);
}

}  // namespace
}  // namespace tauguard::experiments

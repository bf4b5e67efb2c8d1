// Fig. 8 (Sec. III-D, Table II): transition shapes for N'max = 2, 5, 20, z1 = 0.2.
#include <gtest/gtest.h>

#include "apps/experiments/fig8.hpp"

using namespace tauguard::experiments;

TEST(ExperimentFig8, ShapesMatchTableII) {
  const Fig8Data d = computeFig8(0.2, {2.0, 5.0, 20.0});
  ASSERT_EQ(d.shapes.size(), 3u);
  for (const auto& f : d.shapes) {
    SCOPED_TRACE(f.N_prime_max);
    EXPECT_NEAR(f.max_slope, f.N_prime_max, 1e-4 * f.N_prime_max);  // max slope = N'max
    EXPECT_NEAR(f.z_at_max_slope, 0.5 * (f.z1 + f.z2), 1e-4);       // ... at the middle (Table II)
    EXPECT_DOUBLE_EQ(f.z1, 0.2);
    EXPECT_NEAR(f.interval, 1.5 / f.N_prime_max, 1e-12);  // interval = 1.5 / N'max
    EXPECT_LT(f.value_jump_z1, 1e-6);                     // C^0 ...
    EXPECT_LT(f.value_jump_z2, 1e-6);
    for (double s : {f.slope_at_z1, f.slope_at_z2, f.slope_below_z1, f.slope_above_z2})
      EXPECT_LT(std::abs(s), 1e-4 * f.N_prime_max);                 // ... and C^1 at both ends
    EXPECT_NEAR(f.affine_interval / f.interval, 2.0 / 3.0, 1e-12);  // affine: 2/3 of the interval
    EXPECT_NEAR(f.affine_slope_jump, f.N_prime_max, 1e-3 * f.N_prime_max);  // ... but only C^0
  }
  // The paper's three widths: z2 = 0.95, 0.5, 0.275.
  EXPECT_NEAR(d.shapes[0].z2, 0.95, 1e-12);
  EXPECT_NEAR(d.shapes[1].z2, 0.5, 1e-12);
  EXPECT_NEAR(d.shapes[2].z2, 0.275, 1e-12);
}

TEST(ExperimentFig8, CommandChecksPass) {
  const ExperimentResult r = runFig8(OutputOptions{});
  for (const auto& c : r.checks) EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
  EXPECT_TRUE(r.files.empty());
}

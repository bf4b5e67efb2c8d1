#pragma once
/// \file
/// Experiment `fig8`: the transition shapes of the paper's Fig. 8 (Sec. III-D, Eqs. (37),
/// (38), Table II): N_des(z) and dN_des/dz for N'_max = 2, 5, 20 with z1 = 0.2, measured
/// numerically from controller/transition_shaping.hpp, and the affine alternative.

#include <vector>

#include "apps/experiments/experiment_common.hpp"

namespace tauguard::experiments {

struct Fig8Shape {
  double N_prime_max = 0;  ///< requested maximum slope [1/unit of z]
  double z1 = 0, z2 = 0;   ///< from shapingFromMaxSlope
  double interval = 0;     ///< z2 - z1
  double max_slope = 0;    ///< max over a fine grid of the finite-difference slope of N_des
  double z_at_max_slope = 0;
  double slope_at_z1 = 0, slope_at_z2 = 0;  ///< one-sided finite differences from inside [z1, z2]
  double slope_below_z1 = 0, slope_above_z2 = 0;  ///< one-sided from outside
  double value_jump_z1 = 0, value_jump_z2 = 0;    ///< |N(z1 - h) - N(z1 + h)| etc., h = 1e-9
  double affine_interval = 0;    ///< z2 - z1 of the affine shape with the same N'_max
  double affine_slope_jump = 0;  ///< |dN/dz| just inside minus just outside z1 (C^0 only)
};

struct Fig8Data {
  std::vector<Fig8Shape> shapes;
};

/// Measures the three shapes (pure, fast). \p grid: samples per unit of z for the max search.
Fig8Data computeFig8(double z1 = 0.2, const std::vector<double>& N_prime = {2.0, 5.0, 20.0},
                     int grid = 200000);

/// The command: metrics, checks, CSV (fig8.csv) and fig8.png.
ExperimentResult runFig8(const OutputOptions& out);

}  // namespace tauguard::experiments

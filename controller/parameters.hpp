#pragma once
/// \file
/// Controller parameters from YAML (config/controller.yaml), validated at start-up.
///
/// Schema (every key; [req] = required, others default to the values in Config):
///   collision:   F_max [req, N, > 0], d0 [req, m, > 0], zeta [req, >= 0],
///                max_pairs [req, int, 1..1024], form (two_row | relative),
///                project (all | [[link_a, link_b], ...]: only these pairs project level b),
///                priority (identity | distance | input | project; default identity: a fixed
///                  order, continuous; distance re-sorts each cycle and jumps; project: the
///                  pairs of collision.project first, in its order; see torque_law.hpp)
///   transition:  shape (cubic | affine), z1 [req, m, >= 0], and at least one of
///                  z2 [m, > z1]
///                  N_prime_max [1/m, > 0]            -> z2 = z1 + 1.5/N' (cubic), 1/N' (affine)
///                  torque_rate: {tau_dot_max [Nm/s], z_dot_max [m/s], tau_sec_max [Nm]}, all > 0
///                                                    -> N' from Eq. (39)
///                if several are given they must agree within 1 % in N'_max;
///                sigma_lo, sigma_hi [m/rad, 0 <= lo < hi] (rank shaping)
///   environment: the robot-obstacle class (issue 14, docs/obstacles.md); optional, absent: the
///                collision/transition values above and fade_time 0.2. Present:
///                F_max [req, N, > 0], d0 [req, m, > 0], zeta [req, >= 0], shape (cubic | affine),
///                z1 [req, m, >= 0], z2 [req, m, > z1], project (bool, default true),
///                fade_time [s, > 0, default 0.2], max_pairs [int, 1..1024, default 32],
///                max_obstacle_speed [m/s, >= 0, default 2.0: the obstacles' speed bound of
///                the report reach check; faster obstacles are counted and logged]
///   mode: shaped | classical,   classical_epsilon [> 0],   gravity_compensation: bool
///   joint_limits: enabled, tau_max [Nm, > 0], d0 [rad, > 0], zeta [>= 0], z1 [>= 0], z2 [> z1]
///   cartesian:   enabled [req], link [req if enabled], K_t [req, >= 0], K_r [req, >= 0],
///                zeta [>= 0], lambda_reg [>= 0]
///   posture:     enabled, stiffness [>= 0], zeta [>= 0]
/// Unknown and duplicate keys are errors in every mapping (services/config/config_reader.hpp).

#include <string>

#include "controller/torque_law.hpp"
#include "services/config/config_reader.hpp"

namespace tauguard::controller {

/// \brief Reads and validates a controller parameter file. \throws tauguard::ConfigError (file,
/// line, field, reason)
Config loadConfigFile(const std::string& path);

/// Same, from YAML text; \p source_name names it in messages.
Config loadConfigString(const std::string& yaml, const std::string& source_name);

}  // namespace tauguard::controller

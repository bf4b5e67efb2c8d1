#pragma once
/// \file
/// The two lockstep forms compared on one experiment (issue 12 §2, docs/collision.md
/// "Lockstep forms"): same-state (state k answered with state k's own report) and pipelined
/// (state k answered with state k - 1's report, every pair re-evaluated at q_k: the real-time
/// path, deterministic), both in process (apps/pipeline), from the experiment's set-up.
///
/// Two differences are measured:
///  - closed loop: the two runs side by side, per state k, the smallest pair distance of the
///    state (the distance query's, so both runs are measured alike) and the commanded torque
///    (max over the joints of |tau_same - tau_pipelined|); the pipelined run's first state has
///    no report (lower tasks locked for one cycle), so its trajectory departs from there;
///  - per state, on the pipelined run's own states: the pipelined torque against the torque
///    the same-state form would command at that very state (its own report), which isolates
///    what answering from the older report costs; and, for comparison, the torque without the
///    re-evaluation (state k - 1's distances, points and normal used as reported, what the
///    controller did before issue 12), with the largest distance error of those aged pairs.

#include <string>

#include "apps/experiments/system_run.hpp"

namespace tauguard::experiments {

/// Max and RMS of one difference over the compared states.
struct Spread {
  double max = 0.0, rms = 0.0;
  long samples = 0;
};

struct LockstepFormsDifference {
  long steps = 0;
  Spread closed_loop_distance;  ///< [m] smallest pair distance, same-state run vs pipelined run
  Spread closed_loop_torque;    ///< [Nm] commanded torque, the two runs
  Spread per_state_torque;      ///< [Nm] pipelined vs same-state at the pipelined run's states
  Spread stale_torque;          ///< [Nm] without re-evaluation vs same-state, same states
  Spread stale_distance;        ///< [m] aged pair distances vs their value at q_k
  double min_distance = 0.0;    ///< smallest pair distance of the same-state run [m]
};

/// Runs \p spec in process in both forms and measures their differences (file comment).
LockstepFormsDifference compareLockstepForms(const RunSpec& spec);

}  // namespace tauguard::experiments

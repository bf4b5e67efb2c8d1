#pragma once
/// \file
/// Experiment `planar3`: the planar 3-link simulation of the paper's Sec. III-G (Figs. 9-12).
///
/// Plant: config/experiments/planar3.urdf (three z-axis revolute joints, point-like link
/// masses, g = 0 in the plane), M(q) and c(q, qd) from services/model, viscous joint friction
/// tau_f = -b qd, integrated by RK4 at 1 kHz with the command held over the period.
/// Lower level (sec): 2-D Cartesian impedance of the TCP position,
///   tau_sec = J_sec^T (K (x_d - x) + D (xd_d - xd)),  J_sec = rows x, y of the TCP Jacobian,
/// pulled along a cubic reference toward the stretched (singular) configuration.
/// Primary (unilateral): singularity avoidance by the manipulability potential (Sec. III-G)
///   m_kin(q) = sqrt(det(J_sec J_sec^T)),   V_sing = k_s (m_kin - m0)^2 for m_kin <= m0,
///   tau_prim = -(dV_sing/dq)^T = 2 k_s (m0 - m_kin) grad m_kin,
/// direction J_prim = grad m_kin^T (the paper: "directly derives from tau_prim"), z = m_kin.
/// Shaped projection: N = I - a v v^T, v = J_prim^T/|J_prim|, a = 1 - N_des(z), z2 = m0,
/// z1 = m0 - 1.5/N'_max (Eqs. (34), (37), (41)); classical: the same N with a from the hard
/// threshold (31) on the singular value of J = tau_prim^T (|tau_prim| >= eps).
/// tau_cmd = tau_prim + N tau_sec (the paper's Fig. 12).

#include <Eigen/Core>

#include <string>
#include <vector>

#include "apps/experiments/experiment_common.hpp"

namespace tauguard::experiments {

struct Planar3Params {
  std::string urdf;       ///< "" -> config/experiments/planar3.urdf
  double period = 0.001;  ///< [s]
  double duration = 8.0;  ///< [s]
  double friction =
      0.3;           ///< viscous joint friction b [Nms/rad] (the only damping of the self-motion)
  double K = 100.0;  ///< impedance stiffness [N/m]
  double D = 1.0;    ///< impedance damping [Ns/m]: ~5 % of critical, so the transition is crossed
                     ///< several times
  double m0 = 0.12;  ///< manipulability threshold = z2 [m^2]
  double N_prime_max = 30.0;          ///< [1/m^2]: z1 = m0 - 1.5/30 = m0 - 0.05
  double k_s = 25.0;                  ///< gain of V_sing [J/(m^2)^2]
  double classical_eps = 1e-3;        ///< threshold of (31) on |tau_prim| [Nm]
  Eigen::Vector3d q0{0.3, 1.3, 1.2};  ///< initial configuration [rad]
  double goal_angle = -0.35;          ///< the TCP goal: fully stretched arm at this angle [rad]
  double goal_reach = 1.0;  ///< fraction of the total reach (1: the singular configuration itself)
  double t_start = 0.5, t_move = 1.0;  ///< reference: hold, then a cubic to the goal [s]
};

/// One simulation run, sampled at every control period.
struct Planar3Run {
  bool classical = false;
  std::vector<double> t, z, a, tau_prim_norm, along_sec,
      along_proj;  ///< along_*: v^T tau (Fig. 11)
  std::vector<Eigen::Vector3d> q, tau_sec, tau_proj, tau_prim, tau_cmd;
  std::vector<Eigen::Vector2d> x, x_d;
  // Summary
  double max_cmd_step = 0;  ///< max_k |tau_cmd[k] - tau_cmd[k-1]|_inf [Nm]
  double max_cmd_step_t = 0;
  double max_proj_rate = 0;  ///< max |d tau_sec,proj / dt|_inf [Nm/s]
  int switches =
      0;  ///< steps where a changed between 0 and 1 (classical) or left 0 / reached 1 (shaped)
  double min_switch_step = 0;  ///< smallest |tau_cmd step|_inf over the switches
  /// Per switch: step / largest step within +-10 samples (others); min over switches with |v^T
  /// tau_sec| >= 0.1 Nm.
  double min_jump_ratio = 0;
  int jump_events = 0;  ///< switches with |v^T tau_sec| >= 0.1 Nm (where a jump must be visible)
  std::vector<double> switch_times;
  int entries = 0;     ///< times z entered the transition interval from above (a left 0)
  int full_steps = 0;  ///< samples with a = 1
  double max_along_proj_full = 0;  ///< max |v^T tau_sec,proj| over a = 1 [Nm]
  double max_along_sec_full = 0;   ///< max |v^T tau_sec| over a = 1 (for scale) [Nm]
  double max_slope_ratio = 0;      ///< max |da| / |dz| over the run (<= N'max)
  double max_shaping_rate =
      0;  ///< max |da/dt| |v^T tau_sec| [Nm/s]: the projector's part of the torque rate (36)
  double shaping_rate_bound = 0;  ///< (39): N'max * max|dz/dt| * max|v^T tau_sec| [Nm/s]
  double min_z = 0, final_z = 0;
};

struct Planar3Data {
  Planar3Params params;
  double z1 = 0, z2 = 0;
  Planar3Run shaped, classical;
};

/// Runs both projections (deterministic, about 0.1 s of CPU).
Planar3Data computePlanar3(const Planar3Params& p = {});

/// |a[k] - a[k-1]| <= N'max |z[k] - z[k-1]| at every sample of \p s (the shaped run); fails on a
/// jump of the activation (tests/apps/experiments/test_planar3.cpp feeds one).
Check planar3SlopeCheck(const Planar3Run& s, double N_prime_max);
ExperimentResult runPlanar3(const OutputOptions& out);

}  // namespace tauguard::experiments

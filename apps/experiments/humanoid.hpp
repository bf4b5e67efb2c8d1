#pragma once
/// \file
/// Experiments #1-#3 of the paper (Sec. II-D, VI; Tables I, III; Figs. 6, 13, 14, 17) on the
/// default robot justin19, run through apps/pipeline/inproc_pipeline.hpp: the same cycle as
/// the multi-process lockstep run (MuJoCo -> distance query -> controller core -> bridge core).
///
/// "All other joints locked" (the paper's brakes, Exp. #1) is RunSpec::locked_joints:
/// MujocoRobot::lockJoints in process, `tauguard_sim_bridge --lock-joints` as processes; the
/// free arm then moves with the braked robot's dynamics (robot_bridge/mujoco_robot.hpp). The
/// controller does not know about the brakes, as on the real robot.

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "apps/experiments/experiment_common.hpp"
#include "apps/experiments/system_run.hpp"

namespace tauguard::experiments {

// ---------------------------------------------------------------- Experiment #1
/// Table I (config/experiments/exp1.yaml, zeta per run) on exp1_scene.yaml, gravity compensation
/// only, every joint but the left arm's locked, the bridge of exp1_bridge.yaml (no start-up
/// damping). The throw: the user pushes the left hand straight at the right hand, an impulse u
/// at the left hand's point closest to the right hand, along the direction to it; the free arm
/// (7 DOF, the others braked) starts with q'_f = M_ff^-1 J_f^T u, scaled to kinetic_energy.
struct Exp1Params {
  std::vector<double> zetas{0.0, 0.7, 1.0, 1.3};  ///< Table I
  double kinetic_energy =
      0.5;                ///< initial kinetic energy of the left arm [J], the same for every run
  double duration = 3.0;  ///< [s] long enough for the overdamped run to leave d0 (2.5 s)
  /// Throw direction in the left arm's joint space (7 values); empty: the push at the hand above.
  std::vector<double> throw_direction;
  RunMode mode;
};

/// One run (one zeta). "In" and "out" are the moments the hand-hand distance crosses d0 inward
/// and outward (linearly interpolated between the two samples around the crossing).
struct Exp1Run {
  double zeta = 0;
  RunInfo run;
  double kinetic_energy0 = 0;  ///< [J] the free arm's 1/2 q'^T M q' in the first recorded state (=
                               ///< Exp1Params::kinetic_energy)
  double arm_mass = 0;         ///< mass moved by the free joints [kg]
  bool entered = false, left = false;  ///< the hand pair entered d0 / left it again within the run
  double t_in = 0, t_min = 0, t_out = 0;  ///< [s] crossing in, deepest point, crossing out
  // The arm's speed: its kinetic energy T as the RMS speed over its mass, sqrt(2 T / m_arm). With
  // zeta = 0 the fields are conservative and T after the field equals T before (up to what the
  // other fields hold at the two moments); the rate of the hand distance is not conserved in a
  // 7-DOF encounter (the arm turns while it is in the field) and is reported separately.
  double impact_kinetic_energy = 0, rebound_kinetic_energy = 0;  ///< T at in / out [J]
  double impact_speed = 0;                                       ///< sqrt(2 T_in / m_arm) [m/s]
  double rebound_speed = 0;  ///< sqrt(2 T_out / m_arm) [m/s]; if the pair does not leave d0: the
                             ///< largest after the deepest point
  double impact_normal_speed = 0;  ///< -d(d_hh)/dt at in [m/s] (along the hand-hand normal, Fig. 6)
  double rebound_normal_speed = 0;                     ///< d(d_hh)/dt at out [m/s]
  double impact_tcp_speed = 0, rebound_tcp_speed = 0;  ///< |v| of the left TCP at in / out [m/s]
  double min_hand_distance = 0;   ///< min d between the hands [m] (Fig. 6, left column)
  double min_wrist_distance = 0;  ///< min d left hand - right wrist [m] (Fig. 6, right column)
  double min_any_distance = 0;    ///< min over every reported pair [m]
  double penetration = 0;         ///< d0 - min_hand_distance [m]
  double absorbed_energy = 0;  ///< work of the hand-hand field (repulsion + damping) taken from the
                               ///< arm until the deepest point [J]
  double dissipated_energy =
      0;  ///< net work of the hand-hand pair's damping over the whole run [J]
  /// max |E - E(0)| from the throw until the hand pair leaves d0, E = T + the potentials (7) of
  /// every pair the law uses [J]: 0 for a conservative run. (Later the arm swings on and may
  /// meet a joint limit, whose MuJoCo constraint is not conservative.)
  double energy_drift = 0;
  double energy_loss =
      0;  ///< E(0) - E when the hand pair leaves d0 [J]: what the damping of all pairs took
  int max_active_pairs = 0;  ///< most pairs in range of d0 at once (paper: 14 penetrated fields)
  long overflow_cycles = 0;  ///< cycles with more pairs in range than n_p
  int mujoco_contacts = 0;   ///< cycles with a MuJoCo contact (inproc; -1 unknown)
  std::vector<double> t, d_hh, d_hw, ddot_hh, F_hh, Fd_hh, T,
      E;  ///< traces (Fig. 6): distance, rate, forces; energies
};

struct Exp1Data {
  Exp1Params params;
  std::vector<double> dq0;  ///< the throw (size nv)
  std::vector<std::string> locked_joints;
  std::vector<Exp1Run> runs;
};

Exp1Data computeExp1(const Exp1Params& p = {});
/// The set-up of one Exp. #1 run (one zeta): scene, Table I config, bridge, brakes, the throw.
RunSpec exp1Spec(const Exp1Params& p, double zeta);
ExperimentResult runExp1(const OutputOptions& out, const RunMode& mode = {});

// ---------------------------------------------------------------- Experiment #2
/// Table III #2 (config/experiments/exp2.yaml) on config/experiments/exp2_scene.yaml: 1 s hold,
/// the right TCP 0.80 m in 2 s (cubic, peak 0.60 m/s) over the left hand, 2 s back, 1 s settle.
struct Exp2Params {
  double duration = 6.0;     ///< [s]
  double lowpass_hz = 20.0;  ///< the paper's filter before differentiating (Fig. 14): first order
  std::string scene, controller;  ///< "" -> config/experiments/exp2_scene.yaml, exp2.yaml
  RunMode mode;
};

struct Exp2Data {
  Exp2Params params;
  RunInfo run;
  double N_prime_max = 0;        ///< 1.5 / (z2 - z1) of the config [1/m]
  double min_hand_distance = 0;  ///< [m], between the hand volumes (independent distance query)
  double min_any_distance = 0;   ///< smallest reported pair distance [m]
  double peak_torque_rate = 0;   ///< max_k,j |d/dt LP(tau_sec,proj,j)| over the right arm [Nm/s]
  double peak_torque_rate_t = 0;
  double peak_torque_rate_raw = 0;  ///< unfiltered, one-sample difference, 2-norm over all joints
  // The bound from (36), (39), discrete and exact up to the direction term:
  //  tau_p[k] - tau_p[k-1] = N[k] (tau[k] - tau[k-1])  -  sum_i (a_i[k] - a_i[k-1]) v_i v_i^T
  //  tau[k-1]
  //                          -  sum_i a_i[k-1] (v_i v_i^T[k] - v_i v_i^T[k-1]) tau[k-1]
  double max_zdot = 0;          ///< max |d(d_hh)/dt| while the pair is in the transition [m/s]
  double max_tau_along = 0;     ///< max |V^T tau_sec| of the hand pair while in the transition [Nm]
  double max_tau_sec_rate = 0;  ///< max |d tau_sec/dt|_2 (the impedance's own rate) [Nm/s]
  double bound_39 = 0;          ///< N'max * max_zdot * max_tau_along [Nm/s]
  double max_shaping_term = 0;  ///< measured max of the activation term [Nm/s] (<= bound_39)
  double max_direction_term =
      0;  ///< measured max of the direction-rotation term [Nm/s] (not in (39))
  double torque_rate_bound = 0;  ///< bound_39 + max_tau_sec_rate + max_direction_term [Nm/s]
  double max_activation = 0;
  // Why the peak is not the paper's < 60 Nm/s (Fig. 14): where, and what makes it.
  std::array<double, 7>
      peak_rate_proj_joint{};  ///< per right-arm joint: max |d/dt LP(tau_sec,proj,j)| [Nm/s]
  std::array<double, 7>
      peak_rate_sec_joint{};       ///< the same for tau_sec (the impedance before projection)
  int peak_torque_rate_joint = 0;  ///< 1..7, the joint of peak_torque_rate
  double peak_torque_rate_j123 =
      0;  ///< max over joints 1-3, the ones Fig. 14 draws (elbow to wrist omitted)
  double peak_torque_rate_sec =
      0;  ///< max_k,j |d/dt LP(tau_sec,j)|: the impedance's own rate [Nm/s]
  double peak_torque_rate_free =
      0;  ///< max_k,j |d/dt LP(tau_sec,proj,j)| while the hand pair's activation is 0
  double peak_torque_rate_bw2 =
      0;  ///< same as peak_torque_rate, 2nd-order Butterworth 20 Hz instead of 1st order
  double peak_torque_rate_lp10 = 0;  ///< same, 1st order at 10 Hz
  long free_cycles = 0;              ///< cycles with every activation 0
  double min_r_sec = 1, min_r_sec_t = 0;
  // Per-cycle series behind the checks (exp2Checks; NaN where a quantity is not defined):
  std::vector<double>
      z_law;  ///< the hand pair's distance as the law used it [m] (NaN: not in range)
  std::vector<double>
      shaping_term;  ///< |sum_k (a_k[k] - a_k[k-1]) v_k v_k^T tau_sec[k-1]| / h [Nm/s]
  std::vector<double> shaping_bound;   ///< N'max |z[k] - z[k-1]| / h * |V^T tau_sec[k-1]| (Eq. (39)
                                       ///< per cycle) [Nm/s]
  std::vector<double> r_sec_expected;  ///< sqrt(1 - sum_k a_k (2 - a_k) (v_k^T tau_sec)^2 /
                                       ///< |tau_sec|^2), hand pair alone
  double max_tracking_error = 0, final_tracking_error = 0;  ///< |p_d - p| right TCP [m]
  double max_tracking_error_t = 0;
  int mujoco_contacts = 0;
  std::vector<double> t, d_hh, F_hh, a_hh, r_sec, tau_sec_norm, tau_proj_norm, err;
  std::vector<Eigen::VectorXd> tau_sec_arm, tau_proj_arm, tau_rate_arm,
      tau_cmd_arm;  ///< right arm, 7 each
};

Exp2Data computeExp2(const Exp2Params& p = {});
ExperimentResult runExp2(const OutputOptions& out, const RunMode& mode = {});

/// The checks of Exp. #2 that are computed per cycle from Exp2Data's series (each can fail:
/// tests/apps/experiments/test_exp2.cpp feeds perturbed series):
///  - the shaping's slope: |a[k] - a[k-1]| <= N'max |z[k] - z[k-1]| in every cycle;
///  - Eq. (39) per cycle: the activation term of the torque rate <= N'max |z'| |V^T tau_sec|;
///  - r_sec follows from the hand pair alone: |r_sec - r_sec_expected| <= 1e-9 in every cycle
///    (the impedance passes unchanged outside the pair's directions), and it dips (< 0.95).
Check exp2ActivationSlopeCheck(const Exp2Data& d);
Check exp2ShapingTermCheck(const Exp2Data& d);
Check exp2RsecCheck(const Exp2Data& d);
/// Exp. #2 on config/experiments/exp2_slow_scene.yaml: the same path at peak 0.40 m/s (3 s per
/// leg).
Exp2Data computeExp2Slow(const RunMode& mode = {});
/// The paper's 60 Nm/s (Fig. 14) asserted on the slow run: peak |d/dt LP20(tau_sec,proj)| < 60
/// Nm/s.
Check exp2PaperTorqueRateCheck(const Exp2Data& slow);
/// The paper's claims for Exp. #2 with their verdict from \p d (the default run) and \p slow
/// (computeExp2Slow); the 60 Nm/s of Fig. 14 among them.
std::vector<Claim> exp2Claims(const Exp2Data& d, const Exp2Data& slow);

// ---------------------------------------------------------------- Experiment #3
/// Table III #3 (config/experiments/exp3.yaml, priority: project) on exp3_scene.yaml.
struct Exp3Params {
  double duration = 5.0;          ///< [s]
  std::string scene, controller;  ///< "" -> config/experiments/exp3_scene.yaml, exp3.yaml
  RunMode mode;
};

struct Exp3Data {
  Exp3Params params;
  RunInfo run;
  double N_prime_max = 0;
  std::vector<std::string> pair_names;  ///< cpp 1..3 (the paper's text order)
  double min_any_distance = 0, min_hand_distance = 0;
  double min_pair_distance[3] = {0, 0, 0};
  double max_activation[3] = {0, 0, 0};
  double max_activation_step[3] = {0, 0, 0};  ///< max one-cycle |a[k] - a[k-1]| per level
  double max_step_ratio[3] = {0, 0, 0};       ///< max |a[k] - a[k-1]| / |d[k] - d[k-1]| (<= N'max)
  double max_ddot[3] = {0, 0, 0};             ///< max |d'| [m/s]
  double activation_step_bound[3] = {0, 0, 0};  ///< N'max * max |d'| * dt
  long order_violations = 0;  ///< cycles where the law's order was not cpp 1, 2, 3
  long cycles_with_all_three = 0;
  long overflow_cycles = 0;  ///< report overflowed (n_p): the law shifts the distances
  double steady_error = 0;   ///< mean |p_d - p| over 1.5 s < t < 3 s [m] (Fig. 17 bottom)
  double final_error = 0;    ///< at the end (back at the start pose) [m]
  double min_r_sec_hold = 1;
  double tau_sec_hold = 0, tau_proj_hold = 0;  ///< mean norms over the hold [Nm]
  int mujoco_contacts = 0;
  std::vector<double> t, err, tau_sec_norm, tau_proj_norm, tau_cmd_norm, r_sec;
  std::vector<double> a[3], d[3];  ///< activation and the law's distance of cpp 1..3
};

Exp3Data computeExp3(const Exp3Params& p = {});
ExperimentResult runExp3(const OutputOptions& out, const RunMode& mode = {});

}  // namespace tauguard::experiments

#pragma once
/// \file
/// Experiments #1-#3 of the paper (Sec. II-D, VI; Tables I, III; Figs. 6, 13, 14, 17) on the
/// default robot justin19, run through services/pipeline/inproc_pipeline.hpp: the same cycle as
/// the multi-process lockstep run (MuJoCo -> distance query -> controller core -> bridge core).
///
/// "All other joints locked" (the paper's brakes) is simulated kinematically: after every cycle
/// the locked joints are put back to their initial position with zero velocity
/// (MujocoRobot::setState), so only the free arm (7 DOF) moves. The controller does not know
/// about the brakes, as on the real robot.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "experiments/experiment_common.hpp"
#include "experiments/system_run.hpp"

namespace tauguard::experiments {

// ---------------------------------------------------------------- Experiment #1
struct Exp1Params {
  std::vector<double> zetas{0.0, 0.7, 1.0, 1.3};  ///< Table I
  double kinetic_energy = 0.5;                    ///< initial kinetic energy of the left arm [J], the same for every run
  double duration = 1.2;                          ///< [s]
  /// Direction of the throw in the left arm's joint space (7); empty: the minimum-norm joint
  /// velocity that moves the left TCP toward -y (toward the right hand).
  std::vector<double> throw_direction{0, 0, 1, 0, 0, 0, 0};  // left_arm_joint_3: the forearm swings onto the right arm
};

struct Exp1Run {
  double zeta = 0;
  double kinetic_energy0 = 0;      ///< [J] check: = Exp1Params::kinetic_energy
  double impact_speed = 0;         ///< -d(d_hh)/dt when d_hh crosses d0 inward [m/s]
  double rebound_speed = 0;        ///< largest d(d_hh)/dt after the deepest point, until d_hh leaves d0 [m/s]
  double min_hand_distance = 0;    ///< min d between the hands [m] (Fig. 6, left column)
  double min_wrist_distance = 0;   ///< min d left hand - right wrist [m] (Fig. 6, right column)
  double min_any_distance = 0;     ///< min over every reported pair [m]
  double penetration = 0;          ///< d0 - min_hand_distance [m]
  double absorbed_energy = 0;      ///< work of the hand-hand field (repulsion + damping) taken from the arm until max penetration [J]
  double dissipated_energy = 0;    ///< net work of the hand-hand pair's damping over the whole run [J]
  int max_active_pairs = 0;        ///< most pairs in range of d0 at once (paper: 14 penetrated fields)
  int mujoco_contacts = 0;         ///< cycles with a MuJoCo contact
  std::vector<double> t, d_hh, d_hw, ddot_hh, F_hh, Fd_hh;  ///< traces (Fig. 6): distance, rate, repulsive and damping force
};

struct Exp1Data {
  Exp1Params params;
  std::vector<Exp1Run> runs;
};

Exp1Data computeExp1(const Exp1Params& p = {});
ExperimentResult runExp1(const OutputOptions& out, const RunMode& mode = {});

// ---------------------------------------------------------------- Experiment #2
/// Table III #2 (config/experiments/exp2.yaml) on config/experiments/exp2_scene.yaml: 1 s hold,
/// the right TCP 0.80 m in 2 s (cubic, peak 0.60 m/s) over the left hand, 2 s back, 1 s settle.
struct Exp2Params {
  double duration = 6.0;           ///< [s]
  double lowpass_hz = 20.0;        ///< the paper's filter before differentiating (Fig. 14): first order
  std::string scene, controller;   ///< "" -> config/experiments/exp2_scene.yaml, exp2.yaml
  RunMode mode;
};

struct Exp2Data {
  Exp2Params params;
  RunInfo run;
  double N_prime_max = 0;          ///< 1.5 / (z2 - z1) of the config [1/m]
  double min_hand_distance = 0;    ///< [m], between the hand volumes (independent distance query)
  double min_any_distance = 0;     ///< smallest reported pair distance [m]
  double peak_torque_rate = 0;     ///< max_k,j |d/dt LP(tau_sec,proj,j)| over the right arm [Nm/s]
  double peak_torque_rate_t = 0;
  double peak_torque_rate_raw = 0; ///< unfiltered, one-sample difference, 2-norm over all joints
  // The bound from (36), (39), discrete and exact up to the direction term:
  //  tau_p[k] - tau_p[k-1] = N[k] (tau[k] - tau[k-1])  -  sum_i (a_i[k] - a_i[k-1]) v_i v_i^T tau[k-1]
  //                          -  sum_i a_i[k-1] (v_i v_i^T[k] - v_i v_i^T[k-1]) tau[k-1]
  double max_zdot = 0;             ///< max |d(d_hh)/dt| while the pair is in the transition [m/s]
  double max_tau_along = 0;        ///< max |V^T tau_sec| of the hand pair while in the transition [Nm]
  double max_tau_sec_rate = 0;     ///< max |d tau_sec/dt|_2 (the impedance's own rate) [Nm/s]
  double bound_39 = 0;             ///< N'max * max_zdot * max_tau_along [Nm/s]
  double max_shaping_term = 0;     ///< measured max of the activation term [Nm/s] (<= bound_39)
  double max_direction_term = 0;   ///< measured max of the direction-rotation term [Nm/s] (not in (39))
  double torque_rate_bound = 0;    ///< bound_39 + max_tau_sec_rate + max_direction_term [Nm/s]
  double max_activation = 0;
  double max_r_sec_dev_free = 0;   ///< max |r_sec - 1| over cycles with every activation 0
  long free_cycles = 0;
  double min_r_sec = 1, min_r_sec_t = 0;
  double max_tracking_error = 0, final_tracking_error = 0;  ///< |p_d - p| right TCP [m]
  double max_tracking_error_t = 0;
  int mujoco_contacts = 0;
  std::vector<double> t, d_hh, F_hh, a_hh, r_sec, tau_sec_norm, tau_proj_norm, err;
  std::vector<Eigen::VectorXd> tau_sec_arm, tau_proj_arm, tau_rate_arm, tau_cmd_arm;  ///< right arm, 7 each
};

Exp2Data computeExp2(const Exp2Params& p = {});
ExperimentResult runExp2(const OutputOptions& out, const RunMode& mode = {});

// ---------------------------------------------------------------- Experiment #3
/// Table III #3 (config/experiments/exp3.yaml, priority: project) on exp3_scene.yaml.
struct Exp3Params {
  double duration = 5.0;           ///< [s]
  std::string scene, controller;   ///< "" -> config/experiments/exp3_scene.yaml, exp3.yaml
  RunMode mode;
};

struct Exp3Data {
  Exp3Params params;
  RunInfo run;
  double N_prime_max = 0;
  std::vector<std::string> pair_names;   ///< cpp 1..3 (the paper's text order)
  double min_any_distance = 0, min_hand_distance = 0;
  double min_pair_distance[3] = {0, 0, 0};
  double max_activation[3] = {0, 0, 0};
  double max_activation_step[3] = {0, 0, 0};   ///< max one-cycle |a[k] - a[k-1]| per level
  double max_step_ratio[3] = {0, 0, 0};        ///< max |a[k] - a[k-1]| / |d[k] - d[k-1]| (<= N'max)
  double max_ddot[3] = {0, 0, 0};              ///< max |d'| [m/s]
  double activation_step_bound[3] = {0, 0, 0}; ///< N'max * max |d'| * dt
  long order_violations = 0;                   ///< cycles where the law's order was not cpp 1, 2, 3
  long cycles_with_all_three = 0;
  long overflow_cycles = 0;                    ///< report overflowed (n_p): the law shifts the distances
  double steady_error = 0;         ///< mean |p_d - p| over 1.5 s < t < 3 s [m] (Fig. 17 bottom)
  double final_error = 0;          ///< at the end (back at the start pose) [m]
  double min_r_sec_hold = 1;
  double tau_sec_hold = 0, tau_proj_hold = 0;  ///< mean norms over the hold [Nm]
  int mujoco_contacts = 0;
  std::vector<double> t, err, tau_sec_norm, tau_proj_norm, tau_cmd_norm, r_sec;
  std::vector<double> a[3], d[3];              ///< activation and the law's distance of cpp 1..3
};

Exp3Data computeExp3(const Exp3Params& p = {});
ExperimentResult runExp3(const OutputOptions& out, const RunMode& mode = {});

}  // namespace tauguard::experiments

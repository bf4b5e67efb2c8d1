#pragma once
/// \file
/// The whole-body torque law, paper Eq. (45):
///
///   tau_cmd = tau_g + tau_a + N_a ( tau_coll + (prod_{i=1..n_p} N_i) tau_b )
///
///  - tau_g: gravity compensation g(q);
///  - level a (above the collision avoidance): joint-limit avoidance tau_a, projector N_a
///    (joint_limit_avoidance.hpp);
///  - tau_coll: (23) summed over the contact pairs (collision_torque.hpp);
///  - N_i: the transition-shaped pair projectors (42)-(44) (null_space_projector.hpp), or the
///    classical hard switch (24)-(31) in ProjectionMode::Classical (comparison only);
///  - level b: Cartesian impedance, then posture in its null space (cartesian_impedance.hpp).
///
/// Priority order of the pairs is explicit (DESIGN.md §3: "most critical first, or as
/// configured"; YAML collision.priority, config/controller.yaml):
///  - PriorityOrder::Identity (default): a fixed order by pair identity
///    (link_a, link_b, volume_a, volume_b), independent of the distances;
///  - PriorityOrder::Distance: most critical (smallest distance) first, re-sorted each cycle;
///  - PriorityOrder::Input: the order given by the caller. In the process system the caller
///    passes the collision server's report, which is sorted by distance (most critical first,
///    collision_server), so there Input *is* Distance order and jumps like it
///    (TorqueLaw.InputPriorityIsDistanceOrderWhenTheServerSorts). Continuous only for a caller
///    that keeps its order fixed (a library user with its own pair list);
///  - PriorityOrder::Project: the pairs of the links listed in Config::projected_links first,
///    in that list's order (the paper's Exp. #3: cpp 1, 2, 3), then the rest; ties (several
///    volume pairs of one link pair, and the unlisted pairs) in Identity order. As fixed as
///    Identity, hence as continuous.
/// Why Identity and not "most critical first" is the default (the paper is silent, its Exp. #3
/// uses a fixed order): the successive projectors do not commute, N_1 N_2 != N_2 N_1, so
/// re-sorting by distance swaps two partially active projectors in one sample when their
/// distances cross, and tau_cmd jumps by a step that does not shrink with the sample time
/// (TorqueLaw.ShapedLawIsContinuousAndClassicalJumps in tests/controller/test_torque_law.cpp
/// shows it). With a fixed order a pair enters or leaves the set only at a = 0 (N = I), so
/// the law stays continuous. The most critical pairs still win where it matters: when more
/// pairs are in range than max_pairs, the closest are kept (below). The product is applied to
/// the vector from the lowest priority inwards, N_1 (N_2 (... (N_np tau_b))), so the
/// priority-1 pair's projector is applied last and its directions are exactly suppressed at
/// a = 1 (successive projection, Sec. IV). No n x n product is ever formed.
///
/// Pairs farther than max(d0, z2) contribute nothing and are skipped. At most
/// Config::max_pairs pairs are used; if more are in range, the most critical ones are kept
/// and Data::overflow / Data::pairs_dropped report it.
///
/// Per pair, every operation (directional rows, d', reflected masses, tau_coll, projector
/// directions and their application) runs over the joints below the pair's branch-off point
/// only (LawData::support), not over all n joints.
///
/// Failures act and are reported (LawData::faults, a bit set per cycle, and counters):
///  - M(q) not positive definite or not finite (kInertiaNotPositiveDefinite): without
///    M^-1 there are no reflected masses (18), no damping (22), no joint-limit level and no
///    impedance. The law answers with its safe torque, the bridge's safe torque of DESIGN.md §5:
///      tau_cmd = g(q) - D_safe q'   (D_safe = Config::safe_joint_damping; no g if gravity
///    compensation is off), every other term 0, no pair used (n_pairs = 0). M^-1 of an earlier
///    cycle is never reused: it is set to NaN.
///  - the impedance failing (kImpedanceFailed): J M^-1 J^T or Lambda not positive definite or
///    not finite, the double diagonalization (22) failing, or its torque not finite (a NaN
///    target). Its damping cannot be designed (no silent D = 0). Level b is dropped, tau_b = 0
///    (the "fully locked" lower level of DESIGN.md §5, as for missing contact pairs);
///    collision avoidance, joint limits and gravity compensation act as usual.
/// In both cases r_sec = 0 (nothing of level b passes). The law does not ramp: a failure is a
/// state the inputs put it in this cycle (NaN, a massless moving subtree), and it clears the
/// first cycle the inputs are sound again (no state of a failed cycle is reused). The caller
/// (ControllerCore, torque_command) is to report LawData::faults.
///
/// Real-time: LawData is sized once from Model and Config; step() does not allocate.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "controller/cartesian_impedance.hpp"
#include "controller/joint_limit_avoidance.hpp"
#include "controller/null_space_projector.hpp"
#include "controller/repulsive_potential.hpp"
#include "controller/transition_shaping.hpp"
#include "services/contact/contact_pair.hpp"
#include "services/model/model.hpp"

namespace tauguard::controller {

enum class ProjectionMode { Shaped, Classical };
enum class PairForm { TwoRow, Relative };
enum class PriorityOrder { Identity, Distance, Input, Project };

/// Parameters of the environment class (robot-obstacle pairs, issue 14, docs/obstacles.md).
/// Same law as the self pairs (potential (7)/(8), damping (22), transition-shaped activation
/// (34) and projector (42)-(44)), parameters of its own. The obstacle is side b: it moves no
/// joint (J_j = 0, infinite reflected mass), so the damping (22) is designed with the robot
/// side's reflected mass M_d,i alone, D = 2 zeta sqrt(k M_d,i), and acts on the relative
/// velocity along the normal, d' = e^T v_b - J_i q' (v_b: the obstacle's velocity at x_b).
struct EnvironmentParams {
  RepulsiveParams potential{30.0, 0.10};                          ///< F_max [N], d0 [m]
  double zeta = 0.7;                                              ///< damping ratio
  TransitionShaping shaping{TransitionShape::Cubic, 0.05, 0.13};  ///< z1, z2 [m]
  /// Environment pairs project level b (Eq. (45)) even when collision.project lists only
  /// some self pairs; false: they repel but leave level b alone.
  bool project = true;
  /// Law slots of the class, >= 1 (its own: obstacles never take a self pair's slot).
  int max_pairs = 32;
  /// Time [s] over which a vanished obstacle's force and activation fade out, C^1
  /// (controller/obstacle_fade.hpp), > 0.
  double fade_time = 0.2;
  /// Bound [m/s] on the speed of every obstacle's geometry (collision::obstacleSpeed: the
  /// linear speed plus the turn rate times the core's extent), >= 0. The report reach covers
  /// the closest approach within the maximum age at the robot's speed plus this
  /// (ReportReach, docs/obstacles.md); an obstacle reported faster is counted and logged
  /// (ContactIntake::overspeedObstacles). Default 2.0: the hand approach speed of
  /// ISO 13855 (K = 2000 mm/s).
  double max_obstacle_speed = 2.0;
};

struct Config {
  int max_pairs = 64;                     ///< capacity of the pair workspace, >= 1
  RepulsiveParams potential{30.0, 0.10};  ///< Table III #2: F_max 30 N, d0 0.10 m
  double zeta = 0.5;                      ///< Table III: damping ratio of the contact pairs
  TransitionShaping shaping{TransitionShape::Cubic, 0.05, 0.13};  ///< Table III #2
  RankShaping rank;  ///< rank-deficiency shaping of the pair projectors
  PairForm form = PairForm::TwoRow;
  PriorityOrder priority = PriorityOrder::Identity;
  ProjectionMode mode = ProjectionMode::Shaped;
  double classical_epsilon = 1e-3;  ///< eps of (31) in classical mode [m/rad]
  bool gravity_compensation = true;
  /// D_safe [Nms/rad] of the safe torque g(q) - D_safe q' the law answers with when M(q) is
  /// not positive definite (as the bridge's safe torque and ControllerCore's D_lock, 2.0).
  double safe_joint_damping = 2.0;
  JointLimitParams joint_limits;
  CartesianImpedanceParams cartesian;
  PostureParams posture;
  /// Link pairs whose contact pairs project the lower level b (Eqs. (42)-(45)); empty: all.
  /// Pairs not listed still repel (tau_coll) but leave level b alone: the paper's Exp. #2
  /// projects the impedance only into the null space of the hand-hand pair.
  std::vector<std::pair<std::string, std::string>> projected_links;
  /// Robot-obstacle pairs (PairClass::Environment). In the hierarchy (45) they sit in the same
  /// level as the self pairs: their torques add to tau_coll, their projectors join the product
  /// prod N_i applied to level b, after every self pair in the fixed orders (Identity,
  /// Project): a self pair's projector is applied last, so where a self constraint and an
  /// environment constraint conflict on level b, the self constraint is the exact one.
  EnvironmentParams environment;
};

/// Task targets of the lower level b.
struct Targets {
  CartesianTarget cartesian;
  const Eigen::VectorXd* q_posture = nullptr;  ///< size n, required if posture is enabled
};

/// Per used pair, in priority order (index 0 = most critical).
struct PairStatus {
  int input_index = -1;  ///< index into the pairs passed to step()
  double distance = 0.0;
  RepulsiveEval field;                ///< V, F, k at the distance
  double ddot_i = 0.0, ddot_j = 0.0;  ///< (16), relative form: ddot_j = d', ddot_i = 0
  double minv_i = 0.0, minv_j = 0.0;  ///< (18) inverse reflected masses (relative form: minv_i)
  Eigen::Matrix2d D = Eigen::Matrix2d::Zero();  ///< (22); relative form: D(0,0)
  double a_des = 0.0;                    ///< (34) activation from the shaping (or classical switch)
  ProjectorDirections dirs;              ///< projector directions and effective activations
  int n_support_i = 0, n_support_j = 0;  ///< joints of J_i, J_j (LawData::support)
};

/// Why (part of) the law could not be evaluated this cycle; bits of LawData::faults.
enum LawFault : std::uint8_t {
  kLawFaultNone = 0,
  kInertiaNotPositiveDefinite = 1U << 0,  ///< M(q) not SPD / not finite: tau_cmd = safe torque
  kImpedanceFailed = 1U << 1,  ///< J M^-1 J^T, Lambda not SPD, or tau_imp not finite: no level b
};

/// Every buffer of the law, sized once.
struct LawData {
  LawData(
      const model::Model& model,
      const Config& config);  ///< throws std::invalid_argument (unknown TCP link, max_pairs < 1)

  model::Data model_data;
  int nv = 0;
  int tcp_link = -1;
  std::vector<std::pair<int, int>> projected;  ///< resolved projected_links (link indices, a < b)
  Eigen::MatrixXd Minv;  ///< n x n, M^-1 of this cycle
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>
      J_rows;                     ///< 2 max_pairs x n: J_i, J_j (relative: J_rel, 0)
  Eigen::MatrixXd V;              ///< n x 2 max_pairs: projector directions
  std::vector<PairStatus> pairs;  ///< capacity max_pairs; first n_pairs valid
  std::vector<int> order;         ///< capacity max_pairs (selection workspace)
  std::vector<int> support;  ///< max_pairs x n: pair s's joints (J_i's, then J_j's) from s * n on
  int n_pairs = 0;           ///< pairs used this cycle
  bool overflow = false;     ///< more pairs in range than max_pairs
  int pairs_dropped = 0;
  std::uint8_t faults = kLawFaultNone;  ///< LawFault bits of this cycle (0: the full law (45) ran)
  std::uint64_t inertia_fault_cycles =
      0;  ///< cycles with kInertiaNotPositiveDefinite since construction
  std::uint64_t impedance_fault_cycles = 0;  ///< cycles with kImpedanceFailed
  /// tau_cmd is the safe torque g - D_safe q' (M(q) unusable this cycle).
  bool safeTorque() const { return (faults & kInertiaNotPositiveDefinite) != 0; }

  CartesianImpedanceData cartesian;
  Eigen::VectorXd w;  ///< n, M^-1 J^T scratch
  Eigen::VectorXd tau_g, tau_a, a_joint, tau_coll, tau_imp, tau_posture, tau_b, tau_b_proj, tau_cmd;
  double r_sec =
      1.0;  ///< ||tau_b,proj|| / ||tau_b|| (1 when tau_b = 0; 0 when a fault dropped level b)
};

/// \brief One control cycle: model update (computeAll), M^-1, collision torques (23),
/// projectors (42)-(44), joint-limit level, impedance and law (45).
/// \return data.tau_cmd (size n)
const Eigen::VectorXd& step(const model::Model& model, const Config& config, LawData& data,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd,
                            std::span<const ContactPair> pairs, const Targets& targets);

/// The same cycle on a model update already made: data.model_data holds computeAll(q, qd) of
/// this cycle (the controller core's, which the re-evaluation of the pairs has used).
const Eigen::VectorXd& stepAfterModelUpdate(const model::Model& model, const Config& config,
                                            LawData& data,
                                            const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& qd,
                                            std::span<const ContactPair> pairs,
                                            const Targets& targets);

/// Pair slots of the law: Config::max_pairs self pairs plus environment.max_pairs.
int lawCapacity(const Config& config);

/// Largest distance at which a self pair still has an effect: max(d0, z2) (shaped) or d0
/// (classical).
double reachDistance(const Config& config);

/// Same for a pair class: the environment's own d0, z2.
double reachDistance(const Config& config, PairClass cls);

}  // namespace tauguard::controller

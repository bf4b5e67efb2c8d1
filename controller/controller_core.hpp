#pragma once
/// \file
/// What the controller process computes per joint state, without DDS: the law (45) with the
/// contact pairs it has, the Cartesian target from the scene (or one given from outside),
/// and the safe behaviour of DESIGN.md §5 when contact pairs are missing.
///
/// Contact-pair freshness: Fresh = the report of this very state; Aged = the newest report of
/// an earlier state, not older than the maximum age; None = nothing usable -> no lower-priority
/// task: the law runs without level b ("fully locked"), plus joint damping D_lock qd, until
/// usable data returns.
///
/// Re-evaluation at q_k (issue 12 §1, docs/collision.md "Report reach"): a report names the
/// volume pairs that matter; the controller holds the same collision model and recomputes
/// every reported pair exactly at the current state with the closed forms
/// (services/collision/pair_geometry.hpp): distance, witness points, normal, hence the pair
/// rows J_i, J_j (6), (16) at q_k. Points, normal and distance of an older state are never
/// combined with the current kinematics. For the report of state k itself this gives the
/// server's values bit for bit. A report whose volumes are not checked pairs of the model (or
/// sit on other links than it says) is not used (None) and counted (rejectedReports()). What
/// an older report can miss is a pair that came closer than the reporting distance since;
/// the reach sizing (ReportReach) rules out that it reaches a force: the report's reach
/// max(d0, z2) + margin must cover max(d0, z2) plus the closest approach possible within the
/// maximum age.
///
/// Truncation (collision_server's n_p limit, docs/collision.md): when the report overflowed,
/// every pair's distance is evaluated shifted by max(0, reach - cutoff_distance), reach =
/// max(d0, z2) of the law, so a pair that enters or leaves the report through truncation does
/// so where its force and activation are zero (a cutoff beyond the reach shifts nothing). The
/// controller's own limit (Config::max_pairs below the report's count) is handled the same way: the
/// cutoff is then the smaller of the server's and the distance of the closest pair the controller
/// leaves out, so no pair is dropped with force.
///
/// Law faults (torque_law.hpp, "Failures act"): the core reads LawData::faults every cycle
/// and keeps them with their start and end and per-fault cycle counts (LawFaultReport); the
/// controller process puts the bits in every torque_command and the counts in
/// controller_status. When the law answered with its safe torque g - D_safe q' (M(q) unusable)
/// while the contact pairs are missing, D_lock is not added on top: the safe torque is the
/// whole answer, the same whatever the contact state (D_safe alone, as the bridge's).
///
/// ContactIntake holds the rules that decide which report is used for which state (sessions,
/// freshness, the wait for the pairs of a state); the controller process only wires it to DDS.

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "controller/obstacle_fade.hpp"
#include "controller/scene.hpp"
#include "controller/torque_law.hpp"
#include "services/contact/volume_reach.hpp"
#include "services/collision/pair_geometry.hpp"

namespace tauguard::controller {

enum class Contacts : std::uint8_t { Fresh = 0, Aged = 1, None = 2 };

/// The controller's default maximum contact age [states] (`--max-contact-age`); the default
/// collision models' report reach covers it at 1 ms (test
/// Reevaluation.TheDefaultSetUpPassesTheReachCheck).
inline constexpr int kDefaultMaxContactAge = 2;

struct ContactReport {
  std::span<const ContactPair> pairs;
  double reporting_distance = 0.0;
  double cutoff_distance = 0.0;
  int overflow = 0;
  // Environment class (issue 14, docs/obstacles.md): robot-obstacle pairs of the same report.
  std::span<const ContactPair> environment{};  ///< cls Environment, side a robot, b obstacle
  /// Per environment pair: its obstacle as the server used it (re-evaluated at q_k after being
  /// moved by its velocity over the report's age).
  std::span<const collision::Obstacle> environment_obstacles{};
  double environment_cutoff_distance = 0.0;
  int environment_overflow = 0;
  std::uint64_t seq = 0;  ///< the state the report was computed for
};

/// The joint state a message derives from: the bridge session (bridge_id) and its seq.
struct StateId {
  std::uint64_t session = 0;
  std::uint64_t seq = 0;
};

/// What became of an offered contact_pairs report.
enum class PairsOffer : std::uint8_t {
  Taken,       ///< held: used for this or later states
  Invalid,     ///< dropped and counted: count over capacity, NaN/Inf, a link or volume the model
               ///< lacks, an impossible distance or point, a seq ahead of the newest state
  Superseded,  ///< valid but not held: older than the held one, or of a session that is not current
};

/// The controller's contact-freshness and session rules (DESIGN.md §5), without DDS.
///
/// - A report is valid when its count fits the buffer, its reporting and cutoff distances are
///   finite, and every pair names links of the model and has finite distance, points and
///   normal. Plausibility (issue 13 §3): a report of the current session more than kMaxLead
///   states ahead of the newest state is invalid (held, it would supersede every true report
///   until the states catch up: a seq of 2^62 locked the lower tasks for good). With the
///   collision model's volumes given (setVolumes): every pair's volume ids exist and belong to
///   its links, its distance is not below -(depth_a + depth_b) (VolumeReach: -(r_a + r_b) for
///   swept spheres; a -10 m report made the law command 61 857 Nm), and its points in the link
///   frames are within the volumes' reach. Invalid reports are dropped and counted (by rule:
///   invalid(), futureSeq(), implausible()).
/// - Sessions: the session of the newest joint state is current (a new session = the bridge
///   restarted). The first valid report is held whatever its session; then a report replaces
///   the held one if it is of the held one's session and not older, or if the held one is of
///   another session and the report is of the current one. Reports of a third session are
///   never held.
/// - Two reports are held: the newest and, of the same session, the one of the state before it
///   (a newer report moves the held one there), so the report of state k - 1 is still at hand
///   when that of state k has come.
/// - For state k of the current session, the report used is the newest held one of a state
///   s <= k - lag (lag 0: real time and same-state lockstep; 1: pipelined lockstep): Fresh if
///   s == k, Aged if k - max_age <= s < k, None otherwise (nothing held, another session, too
///   old).
/// - Waiting: for state k the controller waits until it holds a report of the current session
///   with s >= k, at most \p budget_ns from the start of the wait (lockstep: 2 s; real time: 0,
///   the controller answers at once). The pipelined lockstep form waits for state k's report
///   too but uses state k - 1's: before it answers state k it holds report k, which it needs
///   for state k + 1 and which cannot be overwritten by report k + 1 (state k + 1 needs the
///   answer to state k first), so the form is deterministic.
class ContactIntake {
 public:
  /// The lockstep budget: reproducible runs wait this long for the pairs of each state.
  static constexpr std::int64_t kLockstepBudgetNs = 2'000'000'000;

  /// \p max_age: states a report may lag behind (>= 0); \p budget_ns: the wait for the pairs
  /// of a state (>= 0); \p lag: the report of state k - lag (or older) serves state k (0 <= lag
  /// <= max_age). Buffers for msg-sized reports (kMaxReportPairs pairs) are reserved.
  /// \throws std::invalid_argument for a negative max_age or budget, a lag outside [0, max_age].
  ContactIntake(const model::Model& model, int max_age, std::int64_t budget_ns, int lag = 0);

  static constexpr std::size_t kMaxReportPairs = 64;  ///< msg::MAX_PAIRS

  /// States a report may be ahead of the newest state taken: the collision server answers a state
  /// the controller may not have taken yet (a few cycles late in real time, one in lockstep).
  static constexpr std::uint64_t kMaxLead = 3;

  /// The collision model's volumes (index = volume id), for the geometric checks; set-up only
  /// (copies). Without them, volume ids and geometry are not checked.
  void setVolumes(std::span<const VolumeReach> volumes) {
    volumes_.assign(volumes.begin(), volumes.end());
  }

  /// A joint state was taken: its session becomes current. Returns true if it replaces another
  /// session (the bridge restarted: the old session's pairs are no longer used).
  bool beginState(StateId state);

  /// Offers a received report of \p n pairs (the first n of \p pairs; n > pairs.size() is
  /// invalid). Body indices are filled in from the model. No allocation.
  PairsOffer offer(StateId from, std::uint32_t n, std::span<const ContactPair> pairs,
                   double reporting_distance, double cutoff_distance, std::uint32_t overflow);

  /// The environment class of the report offered last (call right after offer() returned
  /// Taken; \p obstacles parallel to \p pairs). Pairs beyond the capacity, non-finite ones
  /// or obstacles that fail ObstacleSet's check are refused: \return false (the report's
  /// environment is then empty and counted invalid).
  bool offerEnvironment(std::span<const ContactPair> pairs,
                        std::span<const collision::Obstacle> obstacles, double cutoff_distance,
                        std::uint32_t overflow);

  /// The obstacles' speed bound of the report reach (Config::environment.max_obstacle_speed);
  /// set-up only. Every report's environment obstacles are checked against it
  /// (collision::obstacleSpeed); faster ones are counted, never silently accepted (they are
  /// still used: they are real obstacles). Infinite (the default): nothing is counted.
  void setMaxObstacleSpeed(double v) { max_obstacle_speed_ = v; }
  /// An obstacle of a taken report faster than the bound: which and how fast.
  struct Overspeed {
    std::uint64_t source_id = 0;
    std::uint32_t obstacle_id = 0;
    double speed = 0.0;  ///< collision::obstacleSpeed [m/s]
  };
  /// Obstacles over the bound, counted once per report taken (an obstacle of several pairs of
  /// one report counts once).
  std::uint64_t overspeedObstacles() const { return overspeed_obstacles_; }
  /// Reports taken with at least one obstacle over the bound.
  std::uint64_t overspeedReports() const { return overspeed_reports_; }
  /// The fastest over-speed obstacle of the newest report that had one.
  const Overspeed& lastOverspeed() const { return last_overspeed_; }

  /// Whether the held report is of the current session and of the current state or newer (the
  /// wait for the current state is over).
  bool haveCurrent() const {
    return have_ && held_.id.session == state_.session && held_.id.seq >= state_.seq;
  }
  /// Whether the held report is exactly of the current state.
  bool haveExact() const {
    return have_ && held_.id.session == state_.session && held_.id.seq == state_.seq;
  }
  /// Nanoseconds still to wait at \p now_ns for the pairs of the current state, the wait having
  /// started at \p start_ns: 0 once they are held or the budget is spent.
  std::int64_t waitLeft(std::int64_t start_ns, std::int64_t now_ns) const;

  /// Freshness of the held report for the current state, and (unless None) the report itself,
  /// valid until the next offer.
  Contacts select(ContactReport& report) const;

  std::uint64_t invalid() const { return invalid_; }
  /// Of the invalid reports: those too far ahead of the newest state.
  std::uint64_t futureSeq() const { return future_seq_; }
  /// Of the invalid reports: those with a volume id, distance or point the volumes rule out.
  std::uint64_t implausible() const { return implausible_; }
  int maxAge() const { return max_age_; }
  int lag() const { return lag_; }
  std::int64_t budgetNs() const { return budget_ns_; }
  /// Seq of the report select() used (meaningful unless it returned None).
  std::uint64_t selectedSeq() const { return selected_seq_; }

 private:
  struct Held {
    std::vector<ContactPair> pairs;              ///< capacity kMaxReportPairs
    std::vector<ContactPair> environment;        ///< capacity kMaxEnvironmentPairsInReport
    std::vector<collision::Obstacle> obstacles;  ///< parallel to environment
    double env_cutoff = 0.0;
    std::uint32_t env_overflow = 0;
    StateId id;
    double reporting = 0.0, cutoff = 0.0;
    std::uint32_t overflow = 0;
  };
  bool valid(std::uint32_t n, std::span<const ContactPair> pairs, double reporting,
             double cutoff) const;
  bool plausible(const ContactPair& c) const;
  bool usable(const Held& h) const;
  const model::Model& model_;
  int max_age_, lag_;
  std::int64_t budget_ns_;
  Held held_, previous_;  ///< the newest report; the one before it (same session)
  StateId state_;
  bool have_ = false, have_previous_ = false, have_state_ = false;
  std::uint64_t invalid_ = 0, future_seq_ = 0, implausible_ = 0;
  std::vector<VolumeReach> volumes_;
  mutable std::uint64_t selected_seq_ = 0;
  double max_obstacle_speed_ = std::numeric_limits<double>::infinity();
  std::uint64_t overspeed_obstacles_ = 0, overspeed_reports_ = 0;
  Overspeed last_overspeed_;
};

/// The report reach check (docs/collision.md "Report reach", docs/obstacles.md "Report reach
/// with moving obstacles"): a pair left out of a report of state s is farther than the
/// reporting distance at s; used at state k <= s + max_age, it can have come closer by at most
/// its approach speed times (k - s) T. So the reporting distance must be at least
///   self pairs:        max(d0, z2) + v_max max_age T,
///   environment pairs: max(d0, z2)_env + (v_robot + v_obstacle) max_age T
/// (v_robot bounds the speed of any point of a volume paired with obstacles, v_obstacle is
/// environment.max_obstacle_speed: |d'| <= v_robot + v_obstacle for a robot-obstacle pair)
/// for no pair to reach a force (or an activation) unseen.
struct ReportReach {
  double law_reach = 0.0;       ///< max(d0, z2) of the law [m]
  double reporting = 0.0;       ///< the collision model's reporting distance [m]
  double approach_speed = 0.0;  ///< v_max [m/s]: joint velocity limits or a configured bound
  double urdf_approach_speed = 0.0;  ///< v_max of the URDF's joint velocity limits [m/s]
  int max_age = 0;              ///< states
  double period = 0.0;          ///< T [s]
  // The environment class (0 when the controller takes no obstacles into account).
  double environment_reach = 0.0;        ///< max(d0, z2) of the environment class [m]
  double environment_robot_speed = 0.0;  ///< v_robot [m/s]: maxEnvironmentApproachSpeed
  double obstacle_speed = 0.0;           ///< v_obstacle [m/s]: environment.max_obstacle_speed
  /// max(d0, z2) + v_max max_age T.
  double neededSelf() const { return law_reach + approach_speed * max_age * period; }
  /// max(d0, z2)_env + (v_robot + v_obstacle) max_age T.
  double neededEnvironment() const {
    return environment_reach + (environment_robot_speed + obstacle_speed) * max_age * period;
  }
  double needed() const { return std::max(neededSelf(), neededEnvironment()); }
  bool covers() const { return reporting >= needed() - 1e-12; }
};

/// The report reach of controller parameters \p config on collision model \p cm of \p model,
/// for reports at most \p max_age states old at period \p period [s]: v_max from the URDF's
/// velocity limits, or \p approach_bound [m/s] when it is >= 0. `reporting` is the model's
/// reporting distance. One place for the controller's start-up check and `tauguard fit
/// --controller`, which sizes a model's margin with it.
ReportReach reportReachOf(const model::Model& model, const collision::CollisionModel& cm,
                          const Config& config, int max_age, double period,
                          double approach_bound = -1.0);

/// The collision model for a controller given only its URDF: `<stem>.collision.yaml` beside the
/// URDF if present (config/robots/justin19.urdf -> justin19.collision.yaml, the collision
/// server's default model), else the URDF itself (its <collision> elements). The collision
/// identity check against the server catches any difference.
std::string defaultCollisionModel(const std::string& urdf_path);

/// \brief Throws unless \p r covers(): ConfigError naming \p collision_file, field
/// `reporting.margin`, the numbers and the margin (or maximum age) that would do.
void checkReportReach(const ReportReach& r, const std::string& collision_file);

/// The law's faults as the controller reports them: this cycle's LawFault bits, the bits that
/// started and ended this cycle, and the cycles each fault was present since construction.
struct LawFaultReport {
  std::uint8_t faults = kLawFaultNone;  ///< LawFault bits of this cycle (torque_command.law_faults)
  std::uint8_t began = kLawFaultNone;   ///< set this cycle, not the cycle before
  std::uint8_t ended = kLawFaultNone;   ///< set the cycle before, not this one
  std::uint64_t inertia_cycles = 0;     ///< cycles with kInertiaNotPositiveDefinite (safe torque)
  std::uint64_t impedance_cycles = 0;   ///< cycles with kImpedanceFailed (level b dropped)
  std::uint64_t fault_cycles = 0;       ///< cycles with any fault
};

/// "none", or what the faults in \p bits mean, e.g. "M(q) not positive definite: safe torque".
const char* lawFaultName(std::uint8_t bits);

class ControllerCore {
 public:
  /// \p scene may be null: then targets come from setTarget(). \p lock_damping is D_lock.
  /// \p collision: the collision model the reports are of; every reported pair is re-evaluated
  /// at the state's q with it. Null only for a library user with its own pair list (the
  /// pairs are then used as given); the controller process and the pipeline always give it.
  /// \throws std::invalid_argument (bad sizes, TCP link unknown).
  ControllerCore(const model::Model& model, const Config& config, const Scene* scene, double period,
                 double lock_damping, const collision::CollisionModel* collision);

  /// Sets the Cartesian target (used when there is no scene).
  void setTarget(const CartesianTarget& target) {
    external_target_ = target;
    have_external_ = true;
  }

  /// One cycle. \p seq: the state's sequence number (scene time = (seq - first seq) * period).
  /// \p contacts: Fresh/Aged with \p report, or None; a report that does not cover the law's
  /// reach (reportCoversLaw) or names pairs the collision model does not check counts as None.
  /// With a collision model every reported pair is re-evaluated at \p q. The torque is saturated
  /// to the URDF's effort limits (counted in saturatedCycles): the bridge refuses a command beyond
  /// them as not the controller's. No allocation.
  const Eigen::VectorXd& compute(std::uint64_t seq, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd, Contacts contacts,
                                 const ContactReport& report);

  /// A report is usable only if it covers the law's reach: reporting_distance >= max(d0, z2).
  bool reportCoversLaw(const ContactReport& report) const {
    // Both classes are reported up to the one reporting distance.
    return report.reporting_distance >=
           std::max(reachDistance(config_), reachDistance(config_, PairClass::Environment)) - 1e-12;
  }

  const LawData& law() const { return contacts_ == Contacts::None ? locked_data_ : data_; }
  Contacts contacts() const { return contacts_; }
  /// This cycle's law faults, their start/end and counts (all cycles since construction).
  const LawFaultReport& faults() const { return faults_; }
  const Config& config() const { return config_; }
  const CartesianTarget& target() const { return target_; }
  double sceneTime() const { return scene_time_; }
  /// Cycles whose torque was saturated to an effort limit.
  std::uint64_t saturatedCycles() const { return saturated_cycles_; }
  /// Smallest reported distance this cycle (+inf if none).
  double minDistance() const { return min_distance_; }
  /// Smallest robot-obstacle distance used this cycle (+inf without obstacles).
  double minObstacleDistance() const { return min_obstacle_distance_; }
  /// Environment pairs given to the law this cycle (current and fading).
  std::span<const ContactPair> environmentPairs() const {
    return {env_used_.data(), env_used_.size()};
  }
  /// Pair \p i of those given to the law this cycle (LawData::pairs[k].input_index), its
  /// distance shifted.
  const ContactPair& usedPair(std::size_t i) const { return shifted_[i]; }
  /// The distance shift of this cycle's pairs (max(0, reach - cutoff) when truncated, else 0).
  double truncationShift() const { return shift_; }
  /// The reported pairs of this cycle, re-evaluated at its q (distances not shifted).
  std::span<const ContactPair> evaluatedPairs() const {
    return {evaluated_.data(), evaluated_.size()};
  }
  /// Reports not used because they named pairs the collision model does not check.
  std::uint64_t rejectedReports() const { return rejected_reports_; }

 private:
  const model::Model& model_;
  Config config_, locked_config_;
  LawData data_, locked_data_;
  const Scene* scene_;
  std::optional<TcpTrajectory> trajectory_;
  double period_, lock_damping_;
  std::optional<collision::PairEvaluator> evaluator_;
  std::vector<ContactPair> evaluated_;  ///< capacity ContactIntake::kMaxReportPairs
  std::uint64_t rejected_reports_ = 0;
  std::vector<ContactPair> shifted_;  ///< capacity lawCapacity: self pairs, then environment
  // Environment class: re-evaluated pairs and their obstacles at q_k, the fade, the law's input.
  const collision::CollisionModel* collision_ = nullptr;
  std::optional<ObstacleFade> fade_;
  std::vector<ContactPair> env_evaluated_, env_used_;
  std::vector<collision::Obstacle> env_obstacles_;
  collision::PlacedObstacle placed_obstacle_;
  double min_obstacle_distance_ = 0.0;
  std::vector<double> closest_;  ///< capacity max_pairs + 1: the closest distances (own truncation)
  Eigen::VectorXd q_posture_, tau_;
  CartesianTarget target_, external_target_;
  bool have_external_ = false, started_ = false;
  std::uint64_t first_seq_ = 0;
  double scene_time_ = 0.0, min_distance_ = 0.0, shift_ = 0.0;
  Contacts contacts_ = Contacts::None;
  LawFaultReport faults_;
  std::uint64_t saturated_cycles_ = 0;
  void recordFaults(std::uint8_t bits);
  const Eigen::VectorXd& saturateToEffort();
};

}  // namespace tauguard::controller

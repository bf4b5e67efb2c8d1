#pragma once
/// \file
/// What the controller process computes per joint state, without DDS: the law (45) with the
/// contact pairs it has, the Cartesian target from the scene (or one given from outside),
/// and the safe behaviour of DESIGN.md §5 when contact pairs are missing.
///
/// Contact-pair freshness: Fresh = the pairs of this very state; Aged = the newest pairs, not
/// older than the maximum age; None = nothing usable -> no lower-priority task: the law runs
/// without level b ("fully locked"), plus joint damping D_lock qd, until fresh data returns.
///
/// Truncation (collision_server's n_p limit, docs/collision.md): when the report overflowed,
/// every pair's distance is evaluated shifted by (reporting_distance - cutoff_distance) >= 0,
/// so a pair that enters or leaves the report through truncation does so where its force
/// and activation are zero. The controller's own limit (Config::max_pairs below the report's
/// count) is handled the same way: the cutoff is then the smaller of the server's and the
/// distance of the closest pair the controller leaves out, so no pair is dropped with force.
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

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "controller/scene.hpp"
#include "controller/torque_law.hpp"
#include "services/contact/volume_reach.hpp"

namespace tauguard::controller {

enum class Contacts : std::uint8_t { Fresh = 0, Aged = 1, None = 2 };

struct ContactReport {
  std::span<const ContactPair> pairs;
  double reporting_distance = 0.0;
  double cutoff_distance = 0.0;
  int overflow = 0;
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
/// - For state k of the current session, with the held report of seq s: Fresh if s == k, Aged
///   if k - max_age <= s < k, None otherwise (nothing held, another session, s > k, too old).
/// - Waiting: for state k the controller waits until it holds a report of the current session
///   with s >= k, at most \p budget_ns from the start of the wait (lockstep: 2 s).
class ContactIntake {
 public:
  /// The lockstep budget: reproducible runs wait this long for the pairs of each state.
  static constexpr std::int64_t kLockstepBudgetNs = 2'000'000'000;

  /// \p max_age: states a report may lag behind (>= 0); \p budget_ns: the wait for the pairs
  /// of a state (>= 0). Buffers for msg-sized reports (kMaxReportPairs pairs) are reserved.
  /// \throws std::invalid_argument for a negative max_age or budget.
  ContactIntake(const model::Model& model, int max_age, std::int64_t budget_ns);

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

  /// Whether the held report is of the current session and of the current state or newer (the
  /// wait for the current state is over).
  bool haveCurrent() const {
    return have_ && held_id_.session == state_.session && held_id_.seq >= state_.seq;
  }
  /// Whether the held report is exactly of the current state.
  bool haveExact() const {
    return have_ && held_id_.session == state_.session && held_id_.seq == state_.seq;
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
  std::int64_t budgetNs() const { return budget_ns_; }

 private:
  bool valid(std::uint32_t n, std::span<const ContactPair> pairs, double reporting,
             double cutoff) const;
  bool plausible(const ContactPair& c) const;
  const model::Model& model_;
  int max_age_;
  std::int64_t budget_ns_;
  std::vector<ContactPair> held_;  ///< capacity kMaxReportPairs
  StateId held_id_, state_;
  double reporting_ = 0.0, cutoff_ = 0.0;
  std::uint32_t overflow_ = 0;
  bool have_ = false, have_state_ = false;
  std::uint64_t invalid_ = 0, future_seq_ = 0, implausible_ = 0;
  std::vector<VolumeReach> volumes_;
};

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
  /// \throws std::invalid_argument (bad sizes, TCP link unknown).
  ControllerCore(const model::Model& model, const Config& config, const Scene* scene, double period,
                 double lock_damping);

  /// Sets the Cartesian target (used when there is no scene).
  void setTarget(const CartesianTarget& target) {
    external_target_ = target;
    have_external_ = true;
  }

  /// One cycle. \p seq: the state's sequence number (scene time = (seq - first seq) * period).
  /// \p contacts: Fresh/Aged with \p report, or None; a report that does not cover the law's
  /// reach (reportCoversLaw) counts as None. The torque is saturated to the URDF's effort limits
  /// (counted in saturatedCycles): the bridge refuses a command beyond them as not the
  /// controller's. No allocation.
  const Eigen::VectorXd& compute(std::uint64_t seq, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd, Contacts contacts,
                                 const ContactReport& report);

  /// A report is usable only if it covers the law's reach: reporting_distance >= max(d0, z2).
  bool reportCoversLaw(const ContactReport& report) const {
    return report.reporting_distance >= reachDistance(config_) - 1e-12;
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
  /// Pair \p i of those given to the law this cycle (LawData::pairs[k].input_index), its
  /// distance shifted.
  const ContactPair& usedPair(std::size_t i) const { return shifted_[i]; }
  /// The distance shift of this cycle's pairs (reporting - cutoff when truncated, else 0).
  double truncationShift() const { return shift_; }

 private:
  const model::Model& model_;
  Config config_, locked_config_;
  LawData data_, locked_data_;
  const Scene* scene_;
  std::optional<TcpTrajectory> trajectory_;
  double period_, lock_damping_;
  std::vector<ContactPair> shifted_;  ///< capacity max_pairs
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

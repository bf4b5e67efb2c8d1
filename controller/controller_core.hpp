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
/// and activation are zero.

#include <Eigen/Core>

#include <optional>
#include <span>
#include <vector>

#include "controller/scene.hpp"
#include "controller/torque_law.hpp"

namespace tauguard::controller {

enum class Contacts : std::uint8_t { Fresh = 0, Aged = 1, None = 2 };

struct ContactReport {
  std::span<const ContactPair> pairs;
  double reporting_distance = 0.0;
  double cutoff_distance = 0.0;
  int overflow = 0;
};

class ControllerCore {
 public:
  /// \p scene may be null: then targets come from setTarget(). \p lock_damping is D_lock.
  /// \throws std::invalid_argument (bad sizes, TCP link unknown).
  ControllerCore(const model::Model& model, const Config& config, const Scene* scene, double period, double lock_damping);

  /// Sets the Cartesian target (used when there is no scene).
  void setTarget(const CartesianTarget& target) { external_target_ = target; have_external_ = true; }

  /// One cycle. \p seq: the state's sequence number (scene time = (seq - first seq) * period).
  /// \p contacts: Fresh/Aged with \p report, or None; a report that does not cover the law's
  /// reach (reportCoversLaw) counts as None. No allocation.
  const Eigen::VectorXd& compute(std::uint64_t seq, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                                 Contacts contacts, const ContactReport& report);

  /// A report is usable only if it covers the law's reach: reporting_distance >= max(d0, z2).
  bool reportCoversLaw(const ContactReport& report) const { return report.reporting_distance >= reachDistance(config_) - 1e-12; }

  const LawData& law() const { return contacts_ == Contacts::None ? locked_data_ : data_; }
  Contacts contacts() const { return contacts_; }
  const Config& config() const { return config_; }
  const CartesianTarget& target() const { return target_; }
  double sceneTime() const { return scene_time_; }
  /// Smallest reported distance this cycle (+inf if none).
  double minDistance() const { return min_distance_; }

 private:
  const model::Model& model_;
  Config config_, locked_config_;
  LawData data_, locked_data_;
  const Scene* scene_;
  std::optional<TcpTrajectory> trajectory_;
  double period_, lock_damping_;
  std::vector<ContactPair> shifted_;   ///< capacity kMaxPairs
  Eigen::VectorXd q_posture_, tau_;
  CartesianTarget target_, external_target_;
  bool have_external_ = false, started_ = false;
  std::uint64_t first_seq_ = 0;
  double scene_time_ = 0.0, min_distance_ = 0.0;
  Contacts contacts_ = Contacts::None;
};

}  // namespace tauguard::controller

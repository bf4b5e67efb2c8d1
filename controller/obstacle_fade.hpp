#pragma once
/// \file
/// Fade-out of vanished obstacles (issue 14 §3, docs/obstacles.md).
///
/// An obstacle that exerts force can vanish from one report to the next: its source removed
/// it, its set expired, or the source went silent. Dropping its pairs would step the torque
/// by the whole pair torque (23) and the projector (42)-(44) in one sample. Instead each
/// obstacle carries a phase phi in [0, 1] (0: present in full, 1: gone):
///   phi' = +1/T while the obstacle is absent from the report, -1/T while present,
///   weight w = 1 - s(phi),  s(phi) = 3 phi^2 - 2 phi^3  (C^1: s'(0) = s'(1) = 0),
/// and the law scales the pair's force, damping and activation by w (ContactPair::weight).
/// While absent, its pairs (the robot volumes it was paired with when last seen) are
/// re-evaluated at q_k against the obstacle as last reported, moved on rigidly with its last
/// velocity (a sensor's last estimate is the best one there is; the velocity keeps the damping
/// term continuous). |dw/dt| <= 1.5 / T: the pair's torque changes no faster than that rate
/// times its size, plus what q' and the obstacle's motion change in it. A fade reversed by the
/// obstacle's return is continuous (C^0: the direction of phi' flips). An obstacle never seen
/// before enters with w = 1: it enters at the reporting distance, where its force is zero.
///
/// Sized once (kMaxFading obstacles, each with up to kMaxEnvironmentPairsInReport volumes);
/// update() does not allocate.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "services/collision/obstacles.hpp"
#include "services/contact/contact_pair.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::controller {

/// C^1 fade weight 1 - (3 phi^2 - 2 phi^3), phi clamped to [0, 1].
double fadeWeight(double phi);

class ObstacleFade {
 public:
  static constexpr int kMaxFading = 2 * collision::kMaxEnvironmentPairsInReport;
  static constexpr int kMaxVolumes = collision::kMaxEnvironmentPairsInReport;

  /// \p fade_time T [s], > 0 (Config::environment.fade_time).
  ObstacleFade(const collision::CollisionModel& cm, double fade_time);

  /// \brief One control cycle at time \p t [s] (monotonic): \p current are this cycle's
  /// environment pairs (re-evaluated at q_k), \p obstacles[i] the obstacle pair i names (as
  /// re-evaluated). Writes into \p out (capacity reserved by the caller, cleared here): the
  /// current pairs with their obstacle's weight, then the pairs of absent obstacles still
  /// fading, re-evaluated at the kinematics \p kin. \return the number of fading (absent)
  /// obstacles.
  int update(double t, std::span<const ContactPair> current,
             std::span<const collision::Obstacle> obstacles, const model::Data& kin,
             std::vector<ContactPair>& out);

  /// Weight of an obstacle now (1 if unknown).
  double weight(std::uint64_t source_id, std::uint32_t obstacle_id) const;
  int tracked() const { return n_; }
  std::uint64_t overflow() const { return overflow_; }  ///< obstacles not tracked: no room

 private:
  struct Entry {
    std::uint64_t source_id = 0;
    std::uint32_t obstacle_id = 0;
    collision::Obstacle obstacle;  ///< as last seen
    double t_seen = 0.0;           ///< when last seen [s]
    double phi = 0.0;
    bool present = false;
    std::array<int, kMaxVolumes> volumes{};
    std::array<int, kMaxVolumes> links{};
    int n_volumes = 0;
  };
  int find(std::uint64_t source_id, std::uint32_t obstacle_id) const;
  const collision::CollisionModel& cm_;
  double T_;
  std::array<Entry, kMaxFading> entries_;
  int n_ = 0;
  double t_last_ = 0.0;
  bool started_ = false;
  std::uint64_t overflow_ = 0;
  collision::PlacedObstacle placed_;  ///< scratch (its FCL box is allocated once)
};

}  // namespace tauguard::controller

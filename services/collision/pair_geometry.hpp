#pragma once
/// \file
/// One checked volume pair evaluated exactly at a configuration: signed distance, witness
/// points (world and link frames) and normal, with the closed forms (SSV, half-space) or FCL
/// (box, cylinder, convex), conventions of geometry/ssv_distance.hpp (e from a to b,
/// x_b - x_a = d e). The one place where a volume is placed at the kinematics and a pair's
/// ContactPair is filled in: the collision server's query (collision_server/distance_query.hpp)
/// writes its report with it, and the controller re-evaluates every reported pair at the
/// current state q_k with it, so the same pair at the same q gives the same bits in both.
///
/// The closest approach bound (reach sizing, docs/collision.md "Report reach"): a pair's
/// distance is Lipschitz in time, |d'| <= v_a + v_b with v the largest speed of any point of
/// the pair's volumes (d is the minimum over point pairs, each moving rigidly with its body).
/// With joint speeds |q'_k| <= w_k, a point p of a volume moves at most at
///   sum over the revolute joints k of its chain of w_k * (distance of p from joint k's origin)
///   + sum over the prismatic joints of w_k,
/// and the distance from joint k's origin is bounded, at every q, by the lengths of the fixed
/// translations between k and the volume (triangle inequality; prismatic travel added) plus
/// the volume's bounding sphere. Only joints strictly below the pair's branch-off point count
/// (a shared joint moves both volumes rigidly and leaves d unchanged). No allocation in
/// evaluate().

#include <cstdint>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "services/collision/obstacles.hpp"
#include "services/contact/contact_pair.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::collision {

/// World geometry of volume \p v of \p cm at the kinematics \p kin (forwardKinematics done).
void placeModelVolume(const CollisionModel& cm, const model::Data& kin, int v, PlacedVolume& out);

/// Fills \p out for volumes \p a, \p b (placed as \p pa, \p pb) from their distance \p r: ids,
/// links, bodies, world points, normal, distance and the points in the links' frames.
void fillContactPair(const CollisionModel& cm, int a, int b, const PlacedVolume& pa,
                     const PlacedVolume& pb, const SsvResult& r, ContactPair& out);

/// \brief Fills \p out for robot volume \p a (placed as \p pa) against obstacle \p o from their
/// distance \p r (side a robot, side b obstacle): link_b = volume_b = body_b = -1 (the obstacle
/// moves no joint), point_b_link = point b in the obstacle's frame, velocity_b = the obstacle's
/// velocity at point b, cls = Environment, source_id / obstacle_id of \p o.
void fillEnvironmentPair(const CollisionModel& cm, int a, const PlacedVolume& pa,
                         const PlacedObstacle& o, std::uint64_t source_id, const SsvResult& r,
                         ContactPair& out);

/// \brief Robot volume p.volume_a against obstacle \p o at the kinematics \p kin: overwrites
/// every geometric field of \p p (fillEnvironmentPair). Returns false, leaving \p p unchanged,
/// when the volume is not one the model pairs with obstacles or not on p.link_a.
bool evaluateEnvironmentPair(const CollisionModel& cm, const model::Data& kin,
                             const PlacedObstacle& o, std::uint64_t source_id, ContactPair& p);

/// Re-evaluates reported pairs of one collision model at a configuration.
class PairEvaluator {
 public:
  explicit PairEvaluator(const CollisionModel& cm);

  /// Whether volumes (a, b), in either order, are a checked pair of the model.
  bool checked(int a, int b) const;

  /// \brief \p p's volume pair (volume_a, volume_b, in that order: the normal points from a to
  /// b) at the kinematics \p kin: overwrites every field of \p p. Returns false, leaving \p p
  /// unchanged, when the volumes are not a checked pair of the model or do not sit on
  /// p.link_a, p.link_b (a report of another model).
  bool evaluate(const model::Data& kin, ContactPair& p) const;

  const CollisionModel& model() const { return cm_; }

 private:
  const CollisionModel& cm_;
  int nv_ = 0;
  std::vector<std::uint8_t> checked_;  ///< nv_ x nv_, symmetric
};

/// Upper bound [m/s] on |d'| of every checked pair of \p cm while every joint k moves at most
/// at \p joint_speed[k] (size model.nv; rad/s or m/s). See the file comment.
double maxApproachSpeed(const model::Model& model, const CollisionModel& cm,
                        const std::vector<double>& joint_speed);

/// Upper bound [m/s] on the speed of every point of every volume the model pairs with obstacles
/// (CollisionModel::environment_volumes), every joint k moving at most at \p joint_speed[k]: the
/// robot side's part of |d'| of a robot-obstacle pair (the obstacle's own speed adds to it). The
/// same lever bound as maxApproachSpeed, over the whole chain from the root (an obstacle moves
/// no joint). 0 without environment volumes.
double maxEnvironmentApproachSpeed(const model::Model& model, const CollisionModel& cm,
                                   const std::vector<double>& joint_speed);

/// The URDF's velocity limits per joint; a joint without one (0) is an error naming it.
/// \throws std::invalid_argument
std::vector<double> urdfVelocityLimits(const model::Model& model);

}  // namespace tauguard::collision

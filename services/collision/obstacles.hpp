#pragma once
/// \file
/// Obstacles from the environment (issue 14, docs/obstacles.md): convex primitives in the world
/// frame, published as complete sets by named sources (topic `obstacles`, idl/ObstacleSet), and
/// their signed distance to a robot volume with the collision engine's conventions
/// (geometry/ssv_distance.hpp): the robot volume is side a, the obstacle side b, so the normal e
/// points from the robot to the obstacle and x_b - x_a = d e for every sign of d.
///
/// Shapes: sphere, capsule and the swept-sphere rectangle (a rectangle core inflated by a
/// radius: walls, table tops; the robot's lozenge) are swept-sphere volumes (closed forms,
/// geometry/ssv_distance.hpp); a box goes through FCL 0.7 like the robot's boxes (allocates
/// inside FCL: fine for inspection, not for the 1 kHz query; see docs/collision.md).
///
/// ObstacleWorld holds the newest set of every source (bounded: kMaxObstacleSources sources,
/// kMaxObstacles primitives each, all storage sized at construction) and drops a set whose
/// lifetime has passed since its receipt on the receiver's clock (never a stamp of another
/// host's clock). Nothing here allocates after construction for sphere, capsule and rectangle
/// obstacles (a box obstacle's FCL shape is preallocated per slot and resized in place).

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "services/collision/geometry/volume.hpp"

namespace fcl {
template <typename S>
class Box;
}

namespace tauguard::collision {

inline constexpr int kMaxObstacles = 32;         ///< primitives per set (= IDL MAX_OBSTACLES)
inline constexpr int kMaxObstacleSources = 8;    ///< sources held at once
inline constexpr int kMaxEnvironmentPairs = 16;  ///< = IDL MAX_ENVIRONMENT_PAIRS
inline constexpr int kSourceNameSize = 32;       ///< = IDL char source[32], NUL included

enum class ObstacleShape : std::uint8_t { Sphere = 0, Capsule = 1, Box = 2, SweptRectangle = 3 };

/// Name of a shape as the scene files spell it (sphere, capsule, box, swept_rectangle).
const char* obstacleShapeName(ObstacleShape s);

/// One primitive as published (idl Obstacle), world frame.
struct Obstacle {
  std::uint32_t id = 0;
  ObstacleShape shape = ObstacleShape::Sphere;
  SE3 oMo;                           ///< pose of the primitive's frame in the world
  double radius = 0.0;               ///< sphere, capsule, swept rectangle [m]
  double half_length = 0.0;          ///< capsule: core from -h to +h along z [m]
  Vec3 half_extents = Vec3::Zero();  ///< box (x, y, z); swept rectangle (x, y) [m]
  Vec3 v = Vec3::Zero();             ///< linear velocity of oMo.p, world [m/s]
  Vec3 w = Vec3::Zero();             ///< angular velocity, world [rad/s]

  /// Velocity of the obstacle's material point at world position \p x: v + w x (x - p).
  Vec3 velocityAt(const Vec3& x) const { return v + w.cross(x - oMo.p); }
  /// The obstacle moved rigidly by its velocity for \p dt seconds (constant twist, exact
  /// rotation about its origin): the pose at which the controller re-evaluates a pair at q_k.
  Obstacle advanced(double dt) const;
};

/// Bound [m/s] on the speed of every point of \p o's geometry (its core: the centre, the
/// segment, the rectangle or the box), hence on the rate at which its distance to a fixed
/// point changes: |v| + |w| e, e the largest distance of a core point from the primitive's
/// origin (sphere 0, capsule half_length, rectangle hypot(x, y), box |half_extents|). A sphere
/// turning about its centre does not move its geometry.
double obstacleSpeed(const Obstacle& o);

/// Why an obstacle or a set is refused (ObstacleSet::check); kNone: usable.
enum class ObstacleFault : std::uint8_t {
  kNone = 0,
  kCount,        ///< n outside 0..kMaxObstacles
  kLifetime,     ///< lifetime not finite or <= 0
  kShape,        ///< unknown shape code
  kNotFinite,    ///< NaN / Inf in a pose, size or velocity
  kSize,         ///< a negative size, or a shape without volume (box side 0, sphere r 0)
  kQuaternion,   ///< orientation not unit (|q| - 1 > 1e-6)
  kDuplicateId,  ///< two primitives with one id in one set
  kSourceName,   ///< empty or unterminated source name
};
const char* obstacleFaultName(ObstacleFault f);

/// One source's complete set (idl ObstacleSet).
struct ObstacleSet {
  std::array<char, kSourceNameSize> source{};  ///< NUL-terminated
  std::uint64_t source_id = 0;                 ///< sourceId(source)
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;  ///< the source's clock (informational only)
  double lifetime_s = 0.0;
  int n = 0;
  std::array<Obstacle, kMaxObstacles> obstacles;

  /// First fault of the set, kNone when every field is usable. \p index gets the primitive.
  ObstacleFault check(int* index = nullptr) const;
};

/// FNV-1a 64 of a source name (the pairs' source_id).
std::uint64_t sourceId(std::string_view name);

/// A live primitive placed for distance queries: one collision volume in the world.
struct PlacedObstacle {
  // The fields the exact distance reads first (the query cycles through many obstacles: they
  // share cache lines), then the volume's placement, the bounds, the FCL shape.
  Obstacle obstacle;
  int source = -1;                ///< slot of its source in the ObstacleWorld
  PlacedVolume placed;            ///< its world geometry
  Volume volume;                  ///< world-fixed volume (link -1), frame = the primitive's
  Vec3 bs_center = Vec3::Zero();  ///< bounding sphere, world
  double bs_radius = 0.0;
  Vec3 box_lo = Vec3::Zero(), box_hi = Vec3::Zero();  ///< world axis-aligned bounding box
  FclVolume fcl;  ///< box: FCL shape (preallocated, resized in place)
};

/// A placed obstacle's bounds alone, contiguous in the ObstacleWorld (one or two cache lines
/// each): the query's culling runs on these and touches a PlacedObstacle only for the pairs it
/// computes exactly.
struct ObstacleBounds {
  Vec3 bs_center = Vec3::Zero();
  double bs_radius = 0.0;
  Vec3 box_lo = Vec3::Zero(), box_hi = Vec3::Zero();
};

/// \brief Places \p o into \p out (volumes, world cores, bounds). No allocation.
void placeObstacle(const Obstacle& o, PlacedObstacle& out);

/// \brief Signed distance from robot volume \p a (placed as \p pa, FCL geometry \p fa) to the
/// placed obstacle \p o: robot side a, obstacle side b (normal robot -> obstacle). A sphere
/// obstacle goes straight to the point-core closed forms; every other pair is volumeDistance.
SsvResult obstacleDistance(const Volume& a, const PlacedVolume& pa, const FclVolume& fa,
                           const PlacedObstacle& o);

/// The newest set of every source, with expiry. Sized once; update()/expire() do not allocate.
class ObstacleWorld {
 public:
  ObstacleWorld();

  /// What update() did with a set.
  enum class Update : std::uint8_t { Taken, Refused, NoSlot };
  /// \brief Replaces the set of \p set's source (receipt time \p now_ns, the receiver's
  /// monotonic clock) after ObstacleSet::check; a refused set leaves the source's previous one
  /// in place (and counted in refused()). A new source takes a free slot or is NoSlot.
  Update update(const ObstacleSet& set, std::int64_t now_ns);

  /// \brief Drops every set whose lifetime has passed at \p now_ns (receiver's clock).
  /// \return sets dropped by this call (counted in expired(), the newest name in lastExpired()).
  int expire(std::int64_t now_ns);

  /// Drops a source's set now (its writer is gone); \return whether it held one.
  bool remove(std::uint64_t source_id);

  /// The live primitives of every source, placed: [0, size()).
  int size() const { return n_placed_; }
  const PlacedObstacle& placed(int i) const { return placed_[static_cast<std::size_t>(i)]; }
  /// The bounds of placed(i), contiguous: [0, size()).
  const ObstacleBounds* bounds() const { return bounds_.data(); }
  int sources() const;                           ///< sources holding a live set
  const ObstacleSet* sourceSet(int slot) const;  ///< nullptr if the slot is free
  std::int64_t receivedNs(int slot) const { return received_ns_[static_cast<std::size_t>(slot)]; }
  int slotOf(std::uint64_t source_id) const;

  std::uint64_t expired() const { return expired_; }
  std::uint64_t refused() const { return refused_; }
  std::uint64_t noSlot() const { return no_slot_; }
  const char* lastExpired() const { return last_expired_.data(); }  ///< "" none yet
  ObstacleFault lastFault() const { return last_fault_; }

 private:
  void rebuild();  ///< places every live primitive (after a change)
  std::array<ObstacleSet, kMaxObstacleSources> sets_;
  std::array<bool, kMaxObstacleSources> live_{};
  std::array<std::int64_t, kMaxObstacleSources> received_ns_{};
  std::vector<PlacedObstacle> placed_;  ///< kMaxObstacleSources * kMaxObstacles, sized once
  std::vector<ObstacleBounds> bounds_;  ///< parallel to placed_, sized once
  int n_placed_ = 0;
  std::uint64_t expired_ = 0, refused_ = 0, no_slot_ = 0;
  std::array<char, kSourceNameSize> last_expired_{};
  ObstacleFault last_fault_ = ObstacleFault::kNone;
};

}  // namespace tauguard::collision

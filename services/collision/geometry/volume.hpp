#pragma once
/// \file
/// Collision volumes and the distance between two placed volumes.
///
/// Sphere, capsule, swept-sphere triangle and lozenge (swept-sphere rectangle) are swept-sphere
/// volumes (ssv_distance.hpp) and use the closed forms; a half-space (the floor) against an SSV is
/// closed form too. Box, cylinder and convex mesh use FCL 0.7 (GJK/EPA, signed distance), so they
/// agree with FCL by construction; that path allocates inside FCL (a solver object per call), the
/// closed-form path never does. The default robot uses only closed-form volumes.

#include <memory>
#include <string>
#include <vector>

#include "services/collision/geometry/ssv_distance.hpp"
#include "services/model/model.hpp"

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace tauguard::collision {

using model::SE3;

enum class VolumeType { Sphere, Capsule, SweptTriangle, Lozenge, Box, Cylinder, Convex, Halfspace };

const char* volumeTypeName(VolumeType t);
inline bool isSsv(VolumeType t) {
  return t == VolumeType::Sphere || t == VolumeType::Capsule || t == VolumeType::SweptTriangle ||
         t == VolumeType::Lozenge;
}

/// One convex collision volume, rigidly attached to a link.
/// Geometry is given in the volume frame V, placed in the link frame by X_link_volume:
///  - sphere: core point v[0] (normally 0), radius;  capsule: segment v[0]-v[1], radius;
///  - swept_triangle: triangle v[0..2], radius;
///  - lozenge: rectangle v[0..3] (corners in order around it), radius;
///  - box: half_extents about V's origin;  cylinder: radius, length along V's z, centred;
///  - convex: vertices (the volume is their convex hull), faces in FCL's format;
///  - halfspace: {z <= 0} of V (normal +z of V, boundary plane through V's origin).
struct Volume {
  std::string name;
  VolumeType type = VolumeType::Sphere;
  int link = -1;                     ///< model link index
  SE3 X_link_volume;                 ///< pose of the volume frame in the link frame
  SsvCore core;                      ///< SSV core, volume frame
  double radius = 0.0;               ///< SSV / cylinder radius [m]
  double length = 0.0;               ///< cylinder length [m]
  Vec3 half_extents = Vec3::Zero();  ///< box half sizes [m]
  std::vector<Vec3> vertices;        ///< convex mesh vertices, volume frame
  std::vector<int> faces;         ///< convex mesh faces: n, i0..in-1, n, ... (FCL's Convex format)
  Vec3 bs_center = Vec3::Zero();  ///< bounding sphere centre, volume frame (not for halfspace)
  double bs_radius = 0.0;         ///< bounding sphere radius [m]

  /// Computes bs_center / bs_radius from the geometry; throws std::invalid_argument on bad sizes.
  /// A lozenge's corners must form a rectangle to kRectangleTolerance; they are then made an
  /// exact one (the same centre, sides and normal: a change below that tolerance).
  void finalize();
  /// How far [m] a lozenge's four corners may be from a rectangle: |v0 + v2 - v1 - v3| (a
  /// parallelogram) and the far corner's offset from a right angle.
  static constexpr double kRectangleTolerance = 1e-5;
};

/// Geometry of a volume in the world frame, computed once per query.
struct PlacedVolume {
  SE3 oMv;                        ///< world pose of the volume frame
  SsvCore core;                   ///< SSV core in the world frame (SSV types only)
  Vec3 bs_center = Vec3::Zero();  ///< bounding sphere centre, world frame
  Rectangle rect;                 ///< the core's frame if it is a rectangle (core.n == 4)
};

/// Places a volume given the world pose of its link.
void placeVolume(const Volume& v, const SE3& oMlink, PlacedVolume& out);
/// Places a volume given the world pose of the volume frame itself.
void placeVolumeFrame(const Volume& v, const SE3& oMv, PlacedVolume& out);

/// FCL geometry for a volume: for SSVs the *core* (sphere radius 0 -> point, ...) is not
/// representable, so the full shape is used (sphere, capsule) or the core triangle with the
/// radius subtracted afterwards. Built once at set-up.
struct FclVolume {
  std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
  SE3 X_volume_geometry;      ///< pose of the FCL shape's frame in the volume frame
  double extra_radius = 0.0;  ///< radius to subtract from FCL's distance (triangle, lozenge)
};
FclVolume makeFclVolume(const Volume& v);

/// Signed distance between two placed volumes (conventions of ssv_distance.hpp: normal a -> b,
/// x_b - x_a = d e). Uses the closed forms when both are SSV / half-space, FCL otherwise
/// (fa, fb must then be given).
SsvResult volumeDistance(const Volume& a, const PlacedVolume& pa, const Volume& b,
                         const PlacedVolume& pb, const FclVolume* fa = nullptr,
                         const FclVolume* fb = nullptr);

/// Same through FCL for any types (also used as the reference in tests and benchmarks):
/// fcl::distance with enable_nearest_points and enable_signed_distance.
SsvResult fclVolumeDistance(const PlacedVolume& pa, const FclVolume& fa, const PlacedVolume& pb,
                            const FclVolume& fb, double distance_tolerance = 1e-9);

}  // namespace tauguard::collision

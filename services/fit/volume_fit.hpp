#pragma once
/// \file
/// Fitting swept-sphere volumes (the paper's bounding volumes, Sec. V-A) around a point set:
/// spheres (point core), capsules (segment core, "sphere-swept lines") and lozenges (rectangle
/// core, "sphere-swept rectangles"), each enclosing every point, smallest in volume found by a
/// search over core orientations and radii.
///
/// Enclosure holds by construction: whatever core the search picks, the radius is set to the
/// largest distance of a point from the core (plus the inflation), and fitVolumes() measures
/// the worst margin again on the points it was given.

#include <vector>

#include "services/fit/mesh.hpp"

namespace tauguard::fit {

enum class Shape { Sphere, Capsule, Lozenge };
const char* shapeName(Shape s);  ///< "sphere", "capsule", "lozenge"

/// One fitted volume: the core is the rectangle centre + [-hu, hu] u + [-hv, hv] v (hv = 0 for a
/// capsule, hu = hv = 0 for a sphere), swept by a ball of \p radius. Link frame.
struct FittedVolume {
  Shape shape = Shape::Sphere;
  Vec3 center = Vec3::Zero();
  Vec3 u = Vec3::UnitX(), v = Vec3::UnitY();  ///< unit, orthogonal
  double hu = 0.0, hv = 0.0;                  ///< core half extents [m]
  double radius = 0.0;                        ///< [m]

  /// Distance of \p p from the core (the point / segment / rectangle).
  double coreDistance(const Vec3& p) const;
  /// Steiner's formula for a flat core: 2 A r + (pi/2) P r^2 + (4/3) pi r^3 (A area, P perimeter).
  double volume() const;
  /// Capsule end points centre -/+ hu u.
  Vec3 endA() const { return center - hu * u; }
  Vec3 endB() const { return center + hu * u; }
  /// Lozenge corners in order around the rectangle.
  std::vector<Vec3> corners() const;
};

struct FitOptions {
  int max_volumes = 2;       ///< most volumes per link (a lozenge counts as one)
  double inflation = 0.0;    ///< added to every radius [m] (>= 0)
  double split_gain = 0.15;  ///< a split is kept when it removes this fraction of the volume
  bool allow_lozenge = true;
  bool allow_capsule = true;
  bool allow_sphere = true;
};

/// The volumes of one link and how well they fit.
struct LinkFit {
  std::vector<FittedVolume> volumes;
  double hull_volume = 0.0;   ///< volume of the points' convex hull [m^3]
  double volume = 0.0;        ///< volume of the union of the volumes [m^3] (unionVolume)
  double volume_sum = 0.0;    ///< sum of the volumes [m^3] (their overlaps counted twice)
  double excess = 0.0;        ///< volume / hull_volume - 1 (infinite for a flat hull)
  double worst_margin = 0.0;  ///< min over the points of max over volumes of (r - core distance)
  int points = 0;             ///< points fitted (mesh vertices)
};

/// \brief Fits at most options.max_volumes volumes enclosing every point of \p points.
/// \throws std::invalid_argument for an empty point set or a negative inflation.
LinkFit fitVolumes(const std::vector<Vec3>& points, const FitOptions& options);

/// Same, with the mesh's triangles (indices into \p points): splits into several volumes cut the
/// mesh itself (so a concave link, an L or a U, can be split where it bends); without triangles
/// they cut the points' convex hull.
LinkFit fitVolumes(const std::vector<Vec3>& points, const std::vector<Eigen::Vector3i>& triangles,
                   const FitOptions& options);

/// Cells per axis of the grid on which unionVolume measures a link's fit.
constexpr int kUnionCells = 160;

/// \brief Volume of the union of \p volumes [m^3], their overlaps counted once: the midpoint
/// rule on a grid of \p cells_per_axis cells along the longest side of their bounding box
/// (cubic cells). Each volume marks the cells of its own bounding box whose centre it contains.
/// For one volume the error against Steiner's formula is below 0.5 % at 64 cells, 0.1 % at
/// kUnionCells (test_volume_fit); the cells are sized by the whole box, so volumes small
/// against their spread are measured more coarsely (a link's volumes are not).
double unionVolume(const std::vector<FittedVolume>& volumes, int cells_per_axis = kUnionCells);

/// The worst enclosure margin of \p points in \p volumes (>= 0: every point inside one).
double worstMargin(const std::vector<FittedVolume>& volumes, const std::vector<Vec3>& points);

}  // namespace tauguard::fit

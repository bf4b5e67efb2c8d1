#pragma once
/// \file
/// `tauguard fit`: swept-sphere volumes for every link of a URDF, fitted to its meshes.
///
/// Per link: the vertices of its <collision> geometry (its <visual> geometry when it has no
/// <collision>), in the link frame (the element's <origin> and the mesh's scale applied): mesh
/// files through assimp (STL, COLLADA, OBJ, ...), boxes by their corners, cylinders and spheres by
/// circumscribed polyhedra (so enclosing the points encloses the primitive). Then fitVolumes()
/// (volume_fit.hpp), and the collision YAML of docs/collision.md: spheres, capsules and lozenges.

#include <string>
#include <vector>

#include "services/fit/volume_fit.hpp"

namespace tauguard::fit {

struct RobotFitOptions {
  FitOptions fit;
  std::vector<std::string> package_path;  ///< folders for package:// (before ROS_PACKAGE_PATH)
  std::vector<std::string> skip_links;    ///< links given no volume
  std::vector<std::string> single_links;  ///< links given one volume whatever fit.max_volumes
};

/// The fit of one link.
struct FittedLink {
  std::string link;
  std::string source;  ///< "collision" | "visual"
  std::vector<std::string>
      meshes;                ///< resolved mesh files ("box", "cylinder", "sphere" for primitives)
  std::vector<Vec3> points;  ///< what was enclosed, link frame
  std::vector<Eigen::Vector3i> triangles;  ///< the surface over the points (splits cut it)
  LinkFit fit;
};

struct RobotFit {
  std::string urdf_path;
  std::string robot_name;
  std::vector<FittedLink> links;         ///< links with geometry, URDF order
  std::vector<std::string> skipped;      ///< links skipped by option
  std::vector<std::string> no_geometry;  ///< links without collision or visual geometry
  double meanExcess() const;             ///< mean of the links' excess (links with a hull volume)
};

/// \throws tauguard::ConfigError (URDF file, line of the element, element, reason) for an
/// unreadable URDF, a mesh that cannot be found or read, a geometry type it cannot enclose, or a
/// skipped or single link that does not exist.
RobotFit fitRobot(const std::string& urdf_path, const RobotFitOptions& options);

/// Reporting parameters written into the YAML (docs/collision.md `reporting:`).
/// The defaults are justin19's (config/robots/justin19.collision.yaml): the margin covers the
/// closest approach within the controller's maximum contact age (2 states at 1 ms,
/// docs/collision.md "Report reach"), 64 pairs are the message's capacity (the controller keeps its
/// max_pairs closest).
struct ReportingOptions {
  double d0 = 0.10, z2 = 0.13, margin = 0.06;
  int max_pairs = 64;
};

/// \brief The collision YAML text: `robot:` is \p urdf_relative (the URDF relative to the YAML's
/// folder), `srdf:` \p srdf_relative unless empty. Coordinates are written to the micrometre and
/// radii rounded up so that rounding cannot uncover a vertex.
std::string collisionYaml(const RobotFit& fit, const std::string& urdf_relative,
                          const std::string& srdf_relative, const ReportingOptions& reporting);

/// The fit report: per link type(s), dimensions, hull volume, volume, excess, worst margin.
std::string fitReport(const RobotFit& fit);

}  // namespace tauguard::fit

#pragma once
/// \file
/// Mesh input for fitting collision volumes: URDF mesh URIs resolved to files, the vertices of a
/// mesh file (STL, COLLADA, OBJ, anything Debian's assimp reads), and the convex hull of a point
/// set (qhull), whose volume is the reference for a fitted volume's excess.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace tauguard::fit {

using Vec3 = Eigen::Vector3d;

/// \brief A URDF `<mesh filename>` as a file: `package://PKG/rest` is looked up as
/// `DIR/PKG/rest` for every DIR of \p package_path, then of the environment's
/// ROS_PACKAGE_PATH (colon separated, each entry also tried as the package folder itself when
/// its last component is PKG); `file://` and absolute paths as they are; anything else relative
/// to \p urdf_dir.
/// \throws std::runtime_error naming the URI and every folder tried when nothing is found.
std::string resolveMeshUri(const std::string& uri, const std::string& urdf_dir,
                           const std::vector<std::string>& package_path);

/// The folders of ROS_PACKAGE_PATH (empty when unset).
std::vector<std::string> rosPackagePath();

/// Triangles of a mesh in the frame its file gives (units: the file's; COLLADA `<unit>` is
/// applied, its `up_axis` ignored as ROS does).
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

/// \brief Reads every mesh of \p path with assimp (node transforms applied, vertices joined).
/// \throws std::runtime_error with assimp's reason, or when the file holds no triangle.
TriangleMesh loadMesh(const std::string& path);

/// Convex hull of a point set: its vertices (a subset of the input), outward triangles over
/// them, and its volume. Flat or degenerate inputs give volume 0 (vertices still all kept).
struct ConvexHull {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices, outward normals
  double volume = 0.0;                     ///< [m^3]
};

/// \throws std::runtime_error if fewer than 1 point is given.
ConvexHull convexHull(const std::vector<Vec3>& points);

}  // namespace tauguard::fit

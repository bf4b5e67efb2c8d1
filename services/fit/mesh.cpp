#include "services/fit/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace tauguard::fit {
namespace fs = std::filesystem;

std::vector<std::string> rosPackagePath() {
  std::vector<std::string> out;
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (env == nullptr) return out;
  std::string s = env;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(':', start);
    const std::string part =
        s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!part.empty()) out.push_back(part);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

std::string resolveMeshUri(const std::string& uri, const std::string& urdf_dir,
                           const std::vector<std::string>& package_path) {
  std::error_code ec;
  const std::string pkg_prefix = "package://", file_prefix = "file://";
  if (uri.compare(0, pkg_prefix.size(), pkg_prefix) == 0) {
    const std::string rest = uri.substr(pkg_prefix.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0)
      throw std::runtime_error("mesh '" + uri + "': package:// URI without a package name");
    const std::string pkg = rest.substr(0, slash), inside = rest.substr(slash + 1);
    std::vector<std::string> dirs = package_path;
    for (const std::string& d : rosPackagePath()) dirs.push_back(d);
    std::string tried;
    for (const std::string& d : dirs) {
      // DIR/PKG/rest (DIR holds packages), and DIR/rest when DIR is the package itself.
      for (const fs::path& candidate : {fs::path(d) / pkg / inside, fs::path(d) / inside}) {
        if (candidate == fs::path(d) / inside && fs::path(d).filename() != pkg) continue;
        if (fs::is_regular_file(candidate, ec)) return candidate.lexically_normal().string();
      }
      tried += (tried.empty() ? "" : ", ") + d;
    }
    throw std::runtime_error("mesh '" + uri + "': package '" + pkg + "' not found in " +
                             (tried.empty()
                                  ? std::string("(no folder: give --package-path DIR or "
                                                "set ROS_PACKAGE_PATH)")
                                  : "--package-path / ROS_PACKAGE_PATH folders: " + tried));
  }
  fs::path p = uri.compare(0, file_prefix.size(), file_prefix) == 0
                   ? fs::path(uri.substr(file_prefix.size()))
                   : fs::path(uri);
  if (p.is_relative()) p = fs::path(urdf_dir) / p;
  if (!fs::is_regular_file(p, ec))
    throw std::runtime_error("mesh '" + uri + "': no such file " + p.lexically_normal().string());
  return p.lexically_normal().string();
}

namespace {

void collectNode(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
                 TriangleMesh& out) {
  const aiMatrix4x4 T = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = T * mesh->mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (aiProcess_Triangulate did the rest)
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collectNode(scene, node->mChildren[c], T, out);
}

}  // namespace

TriangleMesh loadMesh(const std::string& path) {
  Assimp::Importer importer;
  // Normals dropped so that JoinIdenticalVertices joins by position (STL repeats a vertex per
  // face). ROS (RViz, MoveIt) ignores COLLADA's up_axis: the mesh is in the link frame as written.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_DropNormals |
                                  aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw std::runtime_error("mesh " + path + ": " + importer.GetErrorString());
  TriangleMesh out;
  collectNode(scene, scene->mRootNode, aiMatrix4x4(), out);
  if (out.triangles.empty()) throw std::runtime_error("mesh " + path + ": no triangle in the file");
  return out;
}

ConvexHull convexHull(const std::vector<Vec3>& points) {
  if (points.empty()) throw std::runtime_error("convex hull of no point");
  ConvexHull hull;
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  qhT qh_qh;
  qhT* qh = &qh_qh;
  FILE* quiet = std::fopen("/dev/null", "w");  // qhull reports flat inputs there, we handle them
  qh_zero(qh, quiet);
  char options[] = "qhull Qt";  // triangulated output
  const int exitcode = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                    options, nullptr, quiet);
  if (exitcode == 0) {
    std::vector<int> index_of(points.size(), -1);
    vertexT* vertex;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      index_of[static_cast<std::size_t>(id)] = static_cast<int>(hull.vertices.size());
      hull.vertices.push_back(points[static_cast<std::size_t>(id)]);
    }
    facetT* facet;
    FORALLfacets {
      int tri[3], k = 0;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) tri[k] = index_of[static_cast<std::size_t>(qh_pointid(qh, vertex->point))];
        ++k;
      }
      if (k != 3) continue;
      Eigen::Vector3i t(tri[0], tri[1], tri[2]);
      const Vec3 n = (hull.vertices[t[1]] - hull.vertices[t[0]])
                         .cross(hull.vertices[t[2]] - hull.vertices[t[0]]);
      const Vec3 normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      if (n.dot(normal) < 0) std::swap(t[1], t[2]);
      hull.triangles.push_back(t);
    }
    // Volume by the divergence theorem over the outward triangles.
    double v6 = 0.0;
    for (const Eigen::Vector3i& t : hull.triangles)
      v6 += hull.vertices[t[0]].dot(hull.vertices[t[1]].cross(hull.vertices[t[2]]));
    hull.volume = v6 / 6.0;
  } else {
    // Flat, collinear or too few points: no volume; every point is a vertex of the "hull".
    hull.vertices = points;
    hull.volume = 0.0;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (quiet != nullptr) std::fclose(quiet);
  return hull;
}

}  // namespace tauguard::fit

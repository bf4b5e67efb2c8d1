#include "services/collision/geometry/volume.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tauguard::collision {

const char* volumeTypeName(VolumeType t) {
  switch (t) {
    case VolumeType::Sphere:
      return "sphere";
    case VolumeType::Capsule:
      return "capsule";
    case VolumeType::SweptTriangle:
      return "swept_triangle";
    case VolumeType::Lozenge:
      return "lozenge";
    case VolumeType::Box:
      return "box";
    case VolumeType::Cylinder:
      return "cylinder";
    case VolumeType::Convex:
      return "convex";
    case VolumeType::Halfspace:
      return "halfspace";
  }
  return "?";
}

namespace {

/// A lozenge's corners checked to form a rectangle (Volume::kRectangleTolerance) and replaced
/// by the exact rectangle of the same centre, sides and normal.
void makeRectangle(SsvCore& c) {
  const Vec3 a = 0.5 * ((c.v[1] - c.v[0]) + (c.v[2] - c.v[3]));  // side along x, 2 hx long
  const Vec3 b = 0.5 * ((c.v[3] - c.v[0]) + (c.v[2] - c.v[1]));  // side along y, 2 hy long
  const double la = a.norm(), lb = b.norm();
  if (!(la > 1e-9) || !(lb > 1e-9))
    throw std::invalid_argument(
        "a lozenge's corners must span a rectangle with two sides longer than 0 (a capsule has "
        "a segment core)");
  const double tol = Volume::kRectangleTolerance;
  // Refuses the corners if \p off [m] is over the tolerance: "... rectangle's<head><off> m<tail>".
  const auto require = [tol](double off, const char* head, const char* tail) {
    if (off <= tol) return;
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "a lozenge's corners must be a rectangle's%s%.3g m%s (the limit is %.0e m)", head,
                  off, tail, tol);
    throw std::invalid_argument(buf);
  };
  require((c.v[0] + c.v[2] - c.v[1] - c.v[3]).norm(), ", in order around it: the third is ",
          " from the second + the fourth - the first");
  const Vec3 u = a / la;
  require(std::abs(u.dot(b)), ": its sides are ",  // the far corner's offset from a right angle
          " from a right angle at the far corner");
  const Vec3 w = (b - u.dot(b) * u).normalized();
  const Vec3 centre = 0.25 * (c.v[0] + c.v[1] + c.v[2] + c.v[3]);
  const double hx = 0.5 * la, hy = 0.5 * lb;
  c.v[0] = centre - hx * u - hy * w;
  c.v[1] = centre + hx * u - hy * w;
  c.v[2] = centre + hx * u + hy * w;
  c.v[3] = centre - hx * u + hy * w;
}

}  // namespace

void Volume::finalize() {
  auto positive = [&](double x, const char* what) {
    if (!(x >= 0.0) || !std::isfinite(x))
      throw std::invalid_argument(std::string(what) + " must be finite and >= 0");
  };
  switch (type) {
    case VolumeType::Sphere:
      core.n = 1;
      break;
    case VolumeType::Capsule:
      core.n = 2;
      break;
    case VolumeType::SweptTriangle:
      core.n = 3;
      break;
    case VolumeType::Lozenge:
      core.n = 4;
      makeRectangle(core);
      break;
    default:
      break;
  }
  if (isSsv(type)) {
    positive(radius, "radius");
    bs_center.setZero();
    for (int i = 0; i < core.n; ++i) bs_center += core.v[i];
    bs_center /= core.n;
    double r = 0.0;
    for (int i = 0; i < core.n; ++i) r = std::max(r, (core.v[i] - bs_center).norm());
    bs_radius = r + radius;
  } else if (type == VolumeType::Box) {
    for (int i = 0; i < 3; ++i) positive(half_extents[i], "size");
    bs_center.setZero();
    bs_radius = half_extents.norm();
  } else if (type == VolumeType::Cylinder) {
    positive(radius, "radius");
    positive(length, "length");
    bs_center.setZero();
    bs_radius = std::hypot(radius, 0.5 * length);
  } else if (type == VolumeType::Convex) {
    if (vertices.size() < 4) throw std::invalid_argument("a convex mesh needs at least 4 vertices");
    bs_center.setZero();
    for (const Vec3& v : vertices) bs_center += v;
    bs_center /= static_cast<double>(vertices.size());
    bs_radius = 0.0;
    for (const Vec3& v : vertices) bs_radius = std::max(bs_radius, (v - bs_center).norm());
  } else {
    bs_center.setZero();
    bs_radius = std::numeric_limits<double>::infinity();
  }
}

void placeVolume(const Volume& v, const SE3& oMlink, PlacedVolume& out) {
  placeVolumeFrame(v, oMlink * v.X_link_volume, out);
}

void placeVolumeFrame(const Volume& v, const SE3& oMv, PlacedVolume& out) {
  out.oMv = oMv;
  out.core.n = v.core.n;
  for (int i = 0; i < v.core.n; ++i) out.core.v[i].noalias() = out.oMv.R * v.core.v[i] + out.oMv.p;
  out.bs_center.noalias() = out.oMv.R * v.bs_center + out.oMv.p;
  if (out.core.n == 4) out.rect = rectangleOf(out.core);  // once here, not once per pair
}

FclVolume makeFclVolume(const Volume& v) {
  FclVolume f;
  switch (v.type) {
    case VolumeType::Sphere:
      f.geometry = std::make_shared<fcl::Sphered>(v.radius);
      f.X_volume_geometry.p = v.core.v[0];
      break;
    case VolumeType::Capsule: {
      const Vec3 d = v.core.v[1] - v.core.v[0];
      const double L = d.norm();
      f.X_volume_geometry.p = 0.5 * (v.core.v[0] + v.core.v[1]);
      if (L <= 1e-12) {
        f.geometry = std::make_shared<fcl::Sphered>(v.radius);
      } else {
        f.geometry = std::make_shared<fcl::Capsuled>(v.radius, L);
        f.X_volume_geometry.R =
            Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d / L).toRotationMatrix();
      }
      break;
    }
    case VolumeType::SweptTriangle:
      // FCL 0.7 has no distance for TriangleP: the core triangle as a flat convex polytope.
      f.geometry = std::make_shared<fcl::Convexd>(
          std::make_shared<std::vector<fcl::Vector3d>>(
              std::vector<fcl::Vector3d>{v.core.v[0], v.core.v[1], v.core.v[2]}),
          2, std::make_shared<std::vector<int>>(std::vector<int>{3, 0, 1, 2, 3, 0, 2, 1}));
      f.extra_radius = v.radius;
      break;
    case VolumeType::Lozenge:
      // The core rectangle as a flat convex polytope, as the triangle.
      f.geometry = std::make_shared<fcl::Convexd>(
          std::make_shared<std::vector<fcl::Vector3d>>(
              std::vector<fcl::Vector3d>{v.core.v[0], v.core.v[1], v.core.v[2], v.core.v[3]}),
          2, std::make_shared<std::vector<int>>(std::vector<int>{4, 0, 1, 2, 3, 4, 0, 3, 2, 1}));
      f.extra_radius = v.radius;
      break;
    case VolumeType::Box:
      f.geometry = std::make_shared<fcl::Boxd>(2.0 * v.half_extents);
      break;
    case VolumeType::Cylinder:
      f.geometry = std::make_shared<fcl::Cylinderd>(v.radius, v.length);
      break;
    case VolumeType::Convex: {
      auto verts =
          std::make_shared<std::vector<fcl::Vector3d>>(v.vertices.begin(), v.vertices.end());
      auto faces = std::make_shared<std::vector<int>>(v.faces);
      int nf = 0;
      for (std::size_t i = 0; i < v.faces.size(); i += static_cast<std::size_t>(v.faces[i]) + 1)
        ++nf;
      f.geometry = std::make_shared<fcl::Convexd>(verts, nf, faces);
      break;
    }
    case VolumeType::Halfspace:
      // FCL's GJK cannot take an unbounded support: a 100 m box whose top face is V's z = 0.
      f.geometry = std::make_shared<fcl::Boxd>(100.0, 100.0, 100.0);
      f.X_volume_geometry.p = Vec3(0.0, 0.0, -50.0);
      break;
  }
  f.geometry->computeLocalAABB();
  return f;
}

namespace {

fcl::Transform3d toFcl(const SE3& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.R;
  T.translation() = X.p;
  return T;
}

SsvResult swapped(const SsvResult& r) {
  SsvResult s;
  s.distance = r.distance;
  s.x_a = r.x_b;
  s.x_b = r.x_a;
  s.normal = -r.normal;
  return s;
}

}  // namespace

constexpr double kPenetrationTolerance = 1e-6;  // [m]
/// ... and at least this fraction of the pair's size (the FCL shapes' bounding radii): libccd's
/// EPA has no iteration bound (`while (1)` until the tolerance is met), and its work grows with
/// size / tolerance. A 70 m capsule around a cylinder (fuzz/regressions/collision_model) took
/// over 100 s at 1e-6 m, 17 s at 1e-5 m; at this fraction 0.3 s. For volumes of robot size
/// (bounding radii summing to 0.2 m or less) the tolerance stays 1e-6 m.
constexpr double kPenetrationRelativeTolerance = 5e-6;

SsvResult fclVolumeDistance(const PlacedVolume& pa, const FclVolume& fa, const PlacedVolume& pb,
                            const FclVolume& fb, double distance_tolerance) {
  // Unsigned first (FCL's closed forms for sphere/capsule pairs are only used without
  // enable_signed_distance); signed (GJK + EPA) only when the volumes overlap.
  const fcl::Transform3d Ta = toFcl(pa.oMv * fa.X_volume_geometry),
                         Tb = toFcl(pb.oMv * fb.X_volume_geometry);
  fcl::DistanceRequestd request(true, false);
  request.distance_tolerance = distance_tolerance;
  fcl::DistanceResultd result;
  fcl::distance(fa.geometry.get(), Ta, fb.geometry.get(), Tb, request, result);
  if (result.min_distance <= 0.0) {
    // EPA with a 1e-9 tolerance can run for minutes on some overlapping pairs (a capsule in a
    // cylinder: fuzz/regressions; 0.5 s under ASan at 1e-6); a penetration depth to 1 um is plenty
    // for a field of d0 = 0.1 m, and the law's force continues linearly below d = 0.
    request.enable_signed_distance = true;
    const double size = fa.geometry->aabb_radius + fb.geometry->aabb_radius;
    request.distance_tolerance =
        std::max({distance_tolerance, kPenetrationTolerance, kPenetrationRelativeTolerance * size});
    result.clear();
    fcl::distance(fa.geometry.get(), Ta, fb.geometry.get(), Tb, request, result);
  }
  const Vec3 p1 = result.nearest_points[0], p2 = result.nearest_points[1];
  SsvResult r;
  const Vec3 d = p2 - p1;
  const double dn = d.norm();
  if (dn > 1e-12) {
    r.normal = (result.min_distance < 0.0 ? -d : d) / dn;
  } else {
    r.normal = pb.bs_center - pa.bs_center;
    r.normal = r.normal.squaredNorm() > 1e-24 ? Vec3(r.normal.normalized()) : Vec3(Vec3::UnitZ());
  }
  r.distance = result.min_distance - fa.extra_radius - fb.extra_radius;
  r.x_a = p1 + fa.extra_radius * r.normal;
  r.x_b = p2 - fb.extra_radius * r.normal;
  return r;
}

SsvResult volumeDistance(const Volume& a, const PlacedVolume& pa, const Volume& b,
                         const PlacedVolume& pb, const FclVolume* fa, const FclVolume* fb) {
  const bool sa = isSsv(a.type), sb = isSsv(b.type);
  if (sa && sb)
    return ssvDistance(pa.core, a.radius, pb.core, b.radius, pa.core.n == 4 ? &pa.rect : nullptr,
                       pb.core.n == 4 ? &pb.rect : nullptr);
  if (sa && b.type == VolumeType::Halfspace) {
    const Vec3 n = pb.oMv.R.col(2);
    return ssvHalfspaceDistance(pa.core, a.radius, n, n.dot(pb.oMv.p));
  }
  if (sb && a.type == VolumeType::Halfspace) {
    const Vec3 n = pa.oMv.R.col(2);
    return swapped(ssvHalfspaceDistance(pb.core, b.radius, n, n.dot(pa.oMv.p)));
  }
  if (fa == nullptr || fb == nullptr)
    throw std::logic_error("volumeDistance: FCL geometry required for this pair");
  return fclVolumeDistance(pa, *fa, pb, *fb);
}

}  // namespace tauguard::collision

#include "services/collision/obstacles.hpp"

#include <fcl/geometry/shape/box.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace tauguard::collision {

const char* obstacleShapeName(ObstacleShape s) {
  switch (s) {
    case ObstacleShape::Sphere:
      return "sphere";
    case ObstacleShape::Capsule:
      return "capsule";
    case ObstacleShape::Box:
      return "box";
    case ObstacleShape::SweptRectangle:
      return "swept_rectangle";
  }
  return "?";
}

const char* obstacleFaultName(ObstacleFault f) {
  switch (f) {
    case ObstacleFault::kNone:
      return "none";
    case ObstacleFault::kCount:
      return "count out of range";
    case ObstacleFault::kLifetime:
      return "lifetime not > 0";
    case ObstacleFault::kShape:
      return "unknown shape";
    case ObstacleFault::kNotFinite:
      return "NaN or Inf";
    case ObstacleFault::kSize:
      return "size negative or without volume";
    case ObstacleFault::kQuaternion:
      return "orientation not a unit quaternion";
    case ObstacleFault::kDuplicateId:
      return "duplicate id";
    case ObstacleFault::kSourceName:
      return "source name empty or unterminated";
  }
  return "?";
}

Obstacle Obstacle::advanced(double dt) const {
  Obstacle o = *this;
  o.oMo.p = oMo.p + v * dt;
  const double angle = w.norm() * dt;
  if (angle > 0.0) o.oMo.R = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix() * oMo.R;
  return o;
}

double obstacleSpeed(const Obstacle& o) {
  double extent = 0.0;
  switch (o.shape) {
    case ObstacleShape::Sphere:
      break;
    case ObstacleShape::Capsule:
      extent = o.half_length;
      break;
    case ObstacleShape::SweptRectangle:
      extent = std::hypot(o.half_extents.x(), o.half_extents.y());
      break;
    case ObstacleShape::Box:
      extent = o.half_extents.norm();
      break;
  }
  return o.v.norm() + o.w.norm() * extent;
}

std::uint64_t sourceId(std::string_view name) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a 64, as services/node/identity.hpp
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

ObstacleFault ObstacleSet::check(int* index) const {
  if (index) *index = -1;
  const std::size_t len = ::strnlen(source.data(), source.size());
  if (len == 0 || len == source.size()) return ObstacleFault::kSourceName;
  if (n < 0 || n > kMaxObstacles) return ObstacleFault::kCount;
  if (!std::isfinite(lifetime_s) || !(lifetime_s > 0.0)) return ObstacleFault::kLifetime;
  for (int i = 0; i < n; ++i) {
    if (index) *index = i;
    const Obstacle& o = obstacles[static_cast<std::size_t>(i)];
    if (static_cast<std::uint8_t>(o.shape) > 3) return ObstacleFault::kShape;
    if (!o.oMo.R.allFinite() || !o.oMo.p.allFinite() || !std::isfinite(o.radius) ||
        !std::isfinite(o.half_length) || !o.half_extents.allFinite() || !o.v.allFinite() ||
        !o.w.allFinite())
      return ObstacleFault::kNotFinite;
    if ((o.oMo.R.transpose() * o.oMo.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6)
      return ObstacleFault::kQuaternion;
    if (o.radius < 0.0 || o.half_length < 0.0 || (o.half_extents.array() < 0.0).any())
      return ObstacleFault::kSize;
    switch (o.shape) {
      case ObstacleShape::Sphere:
      case ObstacleShape::Capsule:
        if (!(o.radius > 0.0)) return ObstacleFault::kSize;
        break;
      case ObstacleShape::Box:
        if (!(o.half_extents.array() > 0.0).all()) return ObstacleFault::kSize;
        break;
      case ObstacleShape::SweptRectangle:
        if (!(o.half_extents.x() > 0.0) || !(o.half_extents.y() > 0.0)) return ObstacleFault::kSize;
        break;
    }
    for (int j = 0; j < i; ++j)
      if (obstacles[static_cast<std::size_t>(j)].id == o.id) return ObstacleFault::kDuplicateId;
  }
  if (index) *index = -1;
  return ObstacleFault::kNone;
}

void placeObstacle(const Obstacle& o, PlacedObstacle& out) {
  out.obstacle = o;
  out.parts = 1;
  Volume& v = out.volume[0];
  v.link = -1;
  v.X_link_volume = SE3::Identity();
  v.radius = o.radius;
  switch (o.shape) {
    case ObstacleShape::Sphere:
      v.type = VolumeType::Sphere;
      v.core.n = 1;
      v.core.v[0].setZero();
      break;
    case ObstacleShape::Capsule:
      v.type = VolumeType::Capsule;
      v.core.n = 2;
      v.core.v[0] = Vec3(0.0, 0.0, -o.half_length);
      v.core.v[1] = Vec3(0.0, 0.0, o.half_length);
      break;
    case ObstacleShape::Box:
      v.type = VolumeType::Box;
      v.radius = 0.0;
      v.half_extents = o.half_extents;
      break;
    case ObstacleShape::SweptRectangle: {
      // Two swept triangles over the halves of the rectangle, sharing the (-x,-y)-(+x,+y)
      // diagonal; the rectangle lies in the primitive's z = 0 plane.
      const double hx = o.half_extents.x(), hy = o.half_extents.y();
      v.type = VolumeType::SweptTriangle;
      v.core.n = 3;
      v.core.v[0] = Vec3(-hx, -hy, 0.0);
      v.core.v[1] = Vec3(hx, -hy, 0.0);
      v.core.v[2] = Vec3(hx, hy, 0.0);
      Volume& u = out.volume[1];
      u.link = -1;
      u.X_link_volume = SE3::Identity();
      u.type = VolumeType::SweptTriangle;
      u.radius = o.radius;
      u.core.n = 3;
      u.core.v[0] = Vec3(-hx, -hy, 0.0);
      u.core.v[1] = Vec3(hx, hy, 0.0);
      u.core.v[2] = Vec3(-hx, hy, 0.0);
      u.finalize();
      out.parts = 2;
      break;
    }
  }
  v.finalize();
  if (o.shape == ObstacleShape::Box) {
    if (!out.fcl.geometry) out.fcl = makeFclVolume(v);  // outside an ObstacleWorld: set-up
    auto* box = static_cast<fcl::Boxd*>(out.fcl.geometry.get());
    box->side = 2.0 * o.half_extents;
    box->computeLocalAABB();
    out.fcl.X_volume_geometry = SE3::Identity();
    out.fcl.extra_radius = 0.0;
  }
  out.box_lo = Vec3::Constant(1e300);
  out.box_hi = Vec3::Constant(-1e300);
  for (int k = 0; k < out.parts; ++k) {
    placeVolumeFrame(out.volume[k], o.oMo, out.placed[k]);
    if (isSsv(out.volume[k].type)) {
      const SsvCore& c = out.placed[k].core;
      for (int j = 0; j < c.n; ++j) {
        out.box_lo = out.box_lo.cwiseMin(c.v[j] - Vec3::Constant(o.radius));
        out.box_hi = out.box_hi.cwiseMax(c.v[j] + Vec3::Constant(o.radius));
      }
    }
  }
  if (o.shape == ObstacleShape::Box) {
    // World AABB of a rotated box: |R| h about the centre.
    const Vec3 e = o.oMo.R.cwiseAbs() * o.half_extents;
    out.box_lo = o.oMo.p - e;
    out.box_hi = o.oMo.p + e;
  }
  if (out.parts == 2) {
    out.rect_corner[0] = out.placed[0].core.v[0];
    out.rect_corner[1] = out.placed[0].core.v[1];
    out.rect_corner[2] = out.placed[0].core.v[2];
    out.rect_corner[3] = out.placed[1].core.v[2];
    out.rect_u = o.oMo.R.col(0);
    out.rect_w = o.oMo.R.col(1);
    out.rect_n = o.oMo.R.col(2);
  }
  if (out.parts == 2) {  // one sphere around both halves: the rectangle's centre, its diagonal
    out.bs_center = o.oMo.p;
    out.bs_radius = std::hypot(o.half_extents.x(), o.half_extents.y()) + o.radius;
  } else {
    out.bs_center = out.placed[0].bs_center;
    out.bs_radius = out.volume[0].bs_radius;
  }
}

namespace {

constexpr double kRectFlat = 1e-10;   // as ssv_distance's kFlat: parallel to the plane
constexpr double kRectTouch = 1e-12;  // as its kTouch: cores touching, the normal undefined

inline void keepCloser(CoreClosest& best, double& best_d2, const Vec3& ca, const Vec3& cb) {
  const double d2 = (cb - ca).squaredNorm();
  if (d2 < best_d2) {
    best_d2 = d2;
    best.c_a = ca;
    best.c_b = cb;
  }
}

/// A point in the rectangle's frame: x, y in its plane (along u, w), h above it (along n).
struct RectLocal {
  double x, y, h;
};
inline RectLocal rectLocal(const PlacedObstacle& o, const Vec3& p) {
  const Vec3 r = p - o.obstacle.oMo.p;
  return {o.rect_u.dot(r), o.rect_w.dot(r), o.rect_n.dot(r)};
}

/// Closest point of the rectangle to the point at \p l (its frame): clamped in the plane.
inline Vec3 closestPointRectangle(const PlacedObstacle& o, const RectLocal& l) {
  const double hx = o.obstacle.half_extents.x(), hy = o.obstacle.half_extents.y();
  return o.obstacle.oMo.p + std::clamp(l.x, -hx, hx) * o.rect_u +
         std::clamp(l.y, -hy, hy) * o.rect_w;
}

/// Segment [p0, p1] (world; \p l0, \p l1 the same ends in the rectangle's frame) - rectangle:
/// the result kept in \p best / \p best_d2 if closer (a crossing gives 0).
void segmentRectangle(const PlacedObstacle& o, const Vec3& p0, const Vec3& p1, const RectLocal& l0,
                      const RectLocal& l1, CoreClosest& best, double& best_d2) {
  const double hx = o.obstacle.half_extents.x(), hy = o.obstacle.half_extents.y();
  const double x0 = l0.x, x1 = l1.x, y0 = l0.y, y1 = l1.y, h0 = l0.h, h1 = l1.h;
  const Vec3 d = p1 - p0;
  if (std::abs(h0 - h1) <= kRectFlat) {
    // Parallel to the plane: clip the segment by the rectangle's prism, take the middle.
    double lo = 0.0, hi = 1.0;
    auto clip = [&](double v0, double vd, double h) {
      if (std::abs(vd) <= 1e-12) {
        if (std::abs(v0) > h) hi = -1.0;
        return;
      }
      double t0 = (-h - v0) / vd, t1 = (h - v0) / vd;
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
    };
    clip(x0, x1 - x0, hx);
    clip(y0, y1 - y0, hy);
    if (lo <= hi) {
      const double t = 0.5 * (lo + hi);
      const Vec3 P = p0 + t * d;
      keepCloser(best, best_d2, P, P - o.rect_n * (h0 + t * (h1 - h0)));
      return;
    }
  } else if ((h0 <= 0.0 && h1 >= 0.0) || (h0 >= 0.0 && h1 <= 0.0)) {
    const double t = h0 / (h0 - h1);
    if (std::abs(x0 + t * (x1 - x0)) <= hx && std::abs(y0 + t * (y1 - y0)) <= hy) {
      const Vec3 X = p0 + t * d;
      keepCloser(best, best_d2, X, X);
      return;
    }
  } else {
    // On one side, both ends over the rectangle: the segment stays in its prism (convex),
    // where the distance is |h|, linear along it: the nearer end is the closest point.
    if (std::abs(x0) <= hx && std::abs(y0) <= hy && std::abs(x1) <= hx && std::abs(y1) <= hy) {
      const bool first = std::abs(h0) <= std::abs(h1);
      const Vec3& p = first ? p0 : p1;
      keepCloser(best, best_d2, p, p - o.rect_n * (first ? h0 : h1));
      return;
    }
    // The whole segment beyond one side (x > hx, say): the rectangle's point closest to any of
    // its points (clamped in the frame) is on that side's edge, so the edge alone gives the
    // distance (and a corner region is on two edges: either does).
    int edge = -1;  // from corner edge to edge + 1 (corners -x-y, +x-y, +x+y, -x+y)
    if (x0 > hx && x1 > hx)
      edge = 1;
    else if (x0 < -hx && x1 < -hx)
      edge = 3;
    else if (y0 > hy && y1 > hy)
      edge = 2;
    else if (y0 < -hy && y1 < -hy)
      edge = 0;
    if (edge >= 0) {
      const CoreClosest e =
          segmentSegment(p0, p1, o.rect_corner[edge], o.rect_corner[(edge + 1) % 4]);
      keepCloser(best, best_d2, e.c_a, e.c_b);
      return;
    }
  }
  // Otherwise the closest pair has its rectangle point on an edge, or an end of the segment
  // over the rectangle. The rectangle's point closest to a point P is P clamped in its frame,
  // on the edge x = hx only if P's x >= hx: an edge is needed only if an end lies beyond (or
  // on) its side (the segment is convex), an end's projection only if it lies over it.
  const bool beyond[4] = {std::min(y0, y1) <= -hy, std::max(x0, x1) >= hx, std::max(y0, y1) >= hy,
                          std::min(x0, x1) <= -hx};
  for (int i = 0; i < 4; ++i) {
    if (!beyond[i]) continue;
    const CoreClosest e = segmentSegment(p0, p1, o.rect_corner[i], o.rect_corner[(i + 1) % 4]);
    keepCloser(best, best_d2, e.c_a, e.c_b);
  }
  if (std::abs(x0) <= hx && std::abs(y0) <= hy) keepCloser(best, best_d2, p0, p0 - o.rect_n * h0);
  if (std::abs(x1) <= hx && std::abs(y1) <= hy) keepCloser(best, best_d2, p1, p1 - o.rect_n * h1);
}

}  // namespace

bool rectangleCoreDistance(const SsvCore& a, const PlacedObstacle& o, CoreClosest& out) {
  CoreClosest best;
  double best_d2 = std::numeric_limits<double>::infinity();
  RectLocal l[3];  // the core's vertices in the rectangle's frame, once
  for (int i = 0; i < a.n; ++i) l[i] = rectLocal(o, a.v[i]);
  if (a.n == 1) {
    keepCloser(best, best_d2, a.v[0], closestPointRectangle(o, l[0]));
  } else if (a.n == 2) {
    segmentRectangle(o, a.v[0], a.v[1], l[0], l[1], best, best_d2);
  } else {
    const Vec3 nt = (a.v[1] - a.v[0]).cross(a.v[2] - a.v[0]);
    const double nt_norm = nt.norm();
    if (!(nt_norm > 1e-12)) return false;  // a degenerate triangle: the engine's own handling
    const Vec3 nh = nt / nt_norm;
    if (nh.cross(o.rect_n).norm() <= 1e-9) return false;  // parallel planes: not unique
    for (int i = 0; i < 3 && best_d2 > 0.0; ++i)
      segmentRectangle(o, a.v[i], a.v[(i + 1) % 3], l[i], l[(i + 1) % 3], best, best_d2);
    // The rectangle's edges crossing the triangle, its corners against it (the edge pairs are
    // done above). As in segmentRectangle, only the edges whose side a vertex of the triangle
    // reaches (a crossing point X of the edge x = hx has x = hx), and only the corners of two
    // such sides (the closest rectangle point to the triangle's point is that point clamped).
    const double hx = o.obstacle.half_extents.x(), hy = o.obstacle.half_extents.y();
    const bool side[4] = {
        std::min({l[0].y, l[1].y, l[2].y}) <= -hy, std::max({l[0].x, l[1].x, l[2].x}) >= hx,
        std::max({l[0].y, l[1].y, l[2].y}) >= hy, std::min({l[0].x, l[1].x, l[2].x}) <= -hx};
    Vec3 m[3];
    for (int i = 0; i < 3; ++i) m[i] = nh.cross(a.v[(i + 1) % 3] - a.v[i]);
    for (int i = 0; i < 4 && best_d2 > 0.0; ++i) {
      if (!side[i]) continue;
      const Vec3& q0 = o.rect_corner[i];
      const Vec3& q1 = o.rect_corner[(i + 1) % 4];
      const double g0 = nh.dot(q0 - a.v[0]), g1 = nh.dot(q1 - a.v[0]);
      if (std::abs(g0 - g1) > kRectFlat && ((g0 <= 0.0 && g1 >= 0.0) || (g0 >= 0.0 && g1 <= 0.0))) {
        const Vec3 X = q0 + (g0 / (g0 - g1)) * (q1 - q0);
        if (m[0].dot(X - a.v[0]) >= 0.0 && m[1].dot(X - a.v[1]) >= 0.0 &&
            m[2].dot(X - a.v[2]) >= 0.0)
          keepCloser(best, best_d2, X, X);
      }
    }
    for (int i = 0; i < 4 && best_d2 > 0.0; ++i) {
      if (!(side[i] && side[(i + 3) % 4])) continue;
      const Vec3& q = o.rect_corner[i];
      keepCloser(best, best_d2, closestPointTriangle(q, a.v[0], a.v[1], a.v[2]), q);
    }
  }
  best.distance = std::sqrt(best_d2);
  out = best;
  return true;
}

SsvResult obstacleDistance(const Volume& a, const PlacedVolume& pa, const FclVolume& fa,
                           const PlacedObstacle& o) {
  if (o.obstacle.shape == ObstacleShape::Sphere && isSsv(a.type)) {
    // A sphere: the robot core's point closest to its centre (the point-core closed forms
    // that coreDistance takes, without its dispatch).
    const Vec3& p = o.placed[0].core.v[0];
    const SsvCore& k = pa.core;
    Vec3 c = k.v[0];
    if (k.n == 2)
      closestPointSegment(p, k.v[0], k.v[1], c);
    else if (k.n == 3)
      c = closestPointTriangle(p, k.v[0], k.v[1], k.v[2]);
    const double dist = (p - c).norm();
    if (dist > kRectTouch) {
      SsvResult r;  // ssvDistance's (1)-(3)
      r.normal = (p - c) / dist;
      r.distance = dist - a.radius - o.obstacle.radius;
      r.x_a = c + a.radius * r.normal;
      r.x_b = p - o.obstacle.radius * r.normal;
      return r;
    }
  }
  if (o.parts == 2 && isSsv(a.type)) {
    CoreClosest c;
    if (rectangleCoreDistance(pa.core, o, c) && c.distance > kRectTouch) {
      SsvResult r;  // ssvDistance's (1)-(3)
      r.normal = (c.c_b - c.c_a) / c.distance;
      r.distance = c.distance - a.radius - o.obstacle.radius;
      r.x_a = c.c_a + a.radius * r.normal;
      r.x_b = c.c_b - o.obstacle.radius * r.normal;
      return r;
    }
  }
  SsvResult best = volumeDistance(a, pa, o.volume[0], o.placed[0], &fa, &o.fcl);
  // Cores touching the first half (core distance 0, ssvDistance's (1) bit for bit): the second
  // cannot be closer, and the first wins a tie.
  const bool first_touches =
      isSsv(a.type) && best.distance <= 0.0 - a.radius - o.volume[0].radius;
  if (o.parts == 2 && !first_touches) {
    const SsvResult r = volumeDistance(a, pa, o.volume[1], o.placed[1], &fa, &o.fcl);
    if (r.distance < best.distance) best = r;
  }
  return best;
}

ObstacleWorld::ObstacleWorld()
    : placed_(kMaxObstacleSources * kMaxObstacles), bounds_(kMaxObstacleSources * kMaxObstacles) {
  Volume box;
  box.type = VolumeType::Box;
  box.half_extents = Vec3::Constant(0.5);
  box.finalize();
  for (PlacedObstacle& p : placed_) p.fcl = makeFclVolume(box);  // resized in place later
}

int ObstacleWorld::slotOf(std::uint64_t source_id) const {
  for (int s = 0; s < kMaxObstacleSources; ++s)
    if (live_[static_cast<std::size_t>(s)] &&
        sets_[static_cast<std::size_t>(s)].source_id == source_id)
      return s;
  return -1;
}

ObstacleWorld::Update ObstacleWorld::update(const ObstacleSet& set, std::int64_t now_ns) {
  const ObstacleFault f = set.check();
  if (f != ObstacleFault::kNone) {
    ++refused_;
    last_fault_ = f;
    return Update::Refused;
  }
  const std::uint64_t id = sourceId(std::string_view(set.source.data()));
  int slot = slotOf(id);
  if (slot < 0) {
    for (int s = 0; s < kMaxObstacleSources && slot < 0; ++s)
      if (!live_[static_cast<std::size_t>(s)]) slot = s;
  }
  if (slot < 0) {
    ++no_slot_;
    return Update::NoSlot;
  }
  const auto k = static_cast<std::size_t>(slot);
  sets_[k] = set;
  sets_[k].source_id = id;
  live_[k] = true;
  received_ns_[k] = now_ns;
  rebuild();
  return Update::Taken;
}

int ObstacleWorld::expire(std::int64_t now_ns) {
  int dropped = 0;
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    if (!live_[k]) continue;
    const double age_s = 1e-9 * static_cast<double>(now_ns - received_ns_[k]);
    if (age_s > sets_[k].lifetime_s) {
      live_[k] = false;
      ++dropped;
      ++expired_;
      last_expired_ = sets_[k].source;
    }
  }
  if (dropped > 0) rebuild();
  return dropped;
}

bool ObstacleWorld::remove(std::uint64_t source_id) {
  const int s = slotOf(source_id);
  if (s < 0) return false;
  live_[static_cast<std::size_t>(s)] = false;
  rebuild();
  return true;
}

int ObstacleWorld::sources() const {
  int n = 0;
  for (bool l : live_) n += l ? 1 : 0;
  return n;
}

const ObstacleSet* ObstacleWorld::sourceSet(int slot) const {
  if (slot < 0 || slot >= kMaxObstacleSources || !live_[static_cast<std::size_t>(slot)])
    return nullptr;
  return &sets_[static_cast<std::size_t>(slot)];
}

void ObstacleWorld::rebuild() {
  n_placed_ = 0;
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    if (!live_[k]) continue;
    for (int i = 0; i < sets_[k].n; ++i) {
      PlacedObstacle& p = placed_[static_cast<std::size_t>(n_placed_++)];
      placeObstacle(sets_[k].obstacles[static_cast<std::size_t>(i)], p);
      p.source = static_cast<int>(k);
      bounds_[static_cast<std::size_t>(n_placed_ - 1)] = {p.bs_center, p.bs_radius, p.box_lo,
                                                          p.box_hi};
    }
  }
}

}  // namespace tauguard::collision

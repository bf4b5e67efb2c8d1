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
  Volume& v = out.volume;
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
      // A lozenge: the rectangle in the primitive's z = 0 plane, its sides along x and y.
      const double hx = o.half_extents.x(), hy = o.half_extents.y();
      v.type = VolumeType::Lozenge;
      v.core.n = 4;
      v.core.v[0] = Vec3(-hx, -hy, 0.0);
      v.core.v[1] = Vec3(hx, -hy, 0.0);
      v.core.v[2] = Vec3(hx, hy, 0.0);
      v.core.v[3] = Vec3(-hx, hy, 0.0);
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
  placeVolumeFrame(v, o.oMo, out.placed);
  out.box_lo = Vec3::Constant(1e300);
  out.box_hi = Vec3::Constant(-1e300);
  if (isSsv(v.type)) {
    const SsvCore& c = out.placed.core;
    for (int j = 0; j < c.n; ++j) {
      out.box_lo = out.box_lo.cwiseMin(c.v[j] - Vec3::Constant(o.radius));
      out.box_hi = out.box_hi.cwiseMax(c.v[j] + Vec3::Constant(o.radius));
    }
  } else {
    // World AABB of a rotated box: |R| h about the centre.
    const Vec3 e = o.oMo.R.cwiseAbs() * o.half_extents;
    out.box_lo = o.oMo.p - e;
    out.box_hi = o.oMo.p + e;
  }
  out.bs_center = out.placed.bs_center;
  out.bs_radius = v.bs_radius;
}

namespace {

constexpr double kTouch = 1e-12;  // as ssv_distance's: cores touching, the normal undefined

}  // namespace

SsvResult obstacleDistance(const Volume& a, const PlacedVolume& pa, const FclVolume& fa,
                           const PlacedObstacle& o) {
  if (o.obstacle.shape == ObstacleShape::Sphere && isSsv(a.type)) {
    // A sphere: the robot core's point closest to its centre (the point-core closed forms
    // that coreDistance takes, without its dispatch).
    const Vec3& p = o.placed.core.v[0];
    const Vec3 c = closestPointCore(p, pa.core, pa.core.n == 4 ? &pa.rect : nullptr);
    const double dist = (p - c).norm();
    if (dist > kTouch) {
      SsvResult r;  // ssvDistance's (1)-(3)
      r.normal = (p - c) / dist;
      r.distance = dist - a.radius - o.obstacle.radius;
      r.x_a = c + a.radius * r.normal;
      r.x_b = p - o.obstacle.radius * r.normal;
      return r;
    }
  }
  return volumeDistance(a, pa, o.volume, o.placed, &fa, &o.fcl);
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

#include "services/node/obstacle_messages.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>

namespace tauguard::node {

namespace {
Eigen::Vector3d vec(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}
void put(const Eigen::Vector3d& v, std::array<double, 3>& a) {
  for (int i = 0; i < 3; ++i) a[static_cast<std::size_t>(i)] = v[i];
}
}  // namespace

void obstacleFromMsg(const msg::Obstacle& m, collision::Obstacle& o) {
  o.id = m.id();
  o.shape = static_cast<collision::ObstacleShape>(m.shape());
  o.oMo.p = vec(m.position());
  const auto& q = m.orientation();
  // Not normalized: a non-unit quaternion must be refused, not silently repaired.
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  o.oMo.R << w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x), 2 * (x * z - w * y),
      2 * (y * z + w * x), w * w - x * x - y * y + z * z;
  o.radius = m.radius();
  o.half_length = m.half_length();
  o.half_extents = vec(m.half_extents());
  if (m.has_velocity()) {
    o.v = vec(m.linear_velocity());
    o.w = vec(m.angular_velocity());
  } else {
    o.v.setZero();
    o.w.setZero();
  }
}

void obstacleToMsg(const collision::Obstacle& o, msg::Obstacle& m) {
  m.id(o.id);
  m.shape(static_cast<std::uint8_t>(o.shape));
  put(o.oMo.p, m.position());
  const Eigen::Quaterniond q(o.oMo.R);
  m.orientation() = {q.w(), q.x(), q.y(), q.z()};
  m.radius(o.radius);
  m.half_length(o.half_length);
  put(o.half_extents, m.half_extents());
  m.has_velocity(!o.v.isZero(0.0) || !o.w.isZero(0.0));
  put(o.v, m.linear_velocity());
  put(o.w, m.angular_velocity());
}

void obstacleSetFromMsg(const msg::ObstacleSet& m, collision::ObstacleSet& s) {
  std::memcpy(s.source.data(), m.source().data(), s.source.size());
  s.source_id = collision::sourceId(
      std::string_view(s.source.data(), ::strnlen(s.source.data(), s.source.size())));
  s.seq = m.seq();
  s.stamp_ns = m.stamp_ns();
  s.lifetime_s = m.lifetime_s();
  s.n = static_cast<int>(std::min<std::uint32_t>(m.n(), 1u << 20));
  const int copy = std::min(s.n, collision::kMaxObstacles);
  for (int i = 0; i < copy; ++i)
    obstacleFromMsg(m.obstacles()[static_cast<std::size_t>(i)],
                    s.obstacles[static_cast<std::size_t>(i)]);
}

void obstacleSetToMsg(const collision::ObstacleSet& s, msg::ObstacleSet& m) {
  std::memcpy(m.source().data(), s.source.data(), s.source.size());
  m.seq(s.seq);
  m.stamp_ns(s.stamp_ns);
  m.lifetime_s(s.lifetime_s);
  m.n(static_cast<std::uint32_t>(s.n));
  for (int i = 0; i < s.n && i < collision::kMaxObstacles; ++i)
    obstacleToMsg(s.obstacles[static_cast<std::size_t>(i)],
                  m.obstacles()[static_cast<std::size_t>(i)]);
}

void environmentPairToMsg(const ContactPair& p, int obstacle_index, msg::EnvironmentPair& m) {
  msg::ContactPair& c = m.pair();
  c.link_a(static_cast<std::int16_t>(p.link_a));
  c.link_b(static_cast<std::int16_t>(p.link_b));
  c.volume_a(static_cast<std::int16_t>(p.volume_a));
  c.volume_b(static_cast<std::int16_t>(p.volume_b));
  put(p.point_a, c.point_a());
  put(p.point_b, c.point_b());
  put(p.point_a_link, c.point_a_link());
  put(p.point_b_link, c.point_b_link());
  put(p.normal, c.normal());
  c.distance(p.distance);
  m.source_id(p.source_id);
  m.obstacle_id(p.obstacle_id);
  m.obstacle_index(static_cast<std::int16_t>(obstacle_index));
  put(p.velocity_b, m.velocity_b());
}

int environmentPairFromMsg(const msg::EnvironmentPair& m, ContactPair& p) {
  const msg::ContactPair& c = m.pair();
  p.link_a = c.link_a();
  p.link_b = c.link_b();
  p.volume_a = c.volume_a();
  p.volume_b = c.volume_b();
  p.body_a = p.body_b = -1;  // the receiver resolves bodies from its model
  p.point_a = vec(c.point_a());
  p.point_b = vec(c.point_b());
  p.point_a_link = vec(c.point_a_link());
  p.point_b_link = vec(c.point_b_link());
  p.normal = vec(c.normal());
  p.distance = c.distance();
  p.cls = PairClass::Environment;
  p.source_id = m.source_id();
  p.obstacle_id = m.obstacle_id();
  p.velocity_b = vec(m.velocity_b());
  p.weight = 1.0;
  return m.obstacle_index();
}

}  // namespace tauguard::node

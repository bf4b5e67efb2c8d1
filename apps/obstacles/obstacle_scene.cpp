#include "apps/obstacles/obstacle_scene.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <set>

#include "services/config/config_reader.hpp"

namespace tauguard::obstacles {

namespace {

Eigen::Vector3d vec3(const ConfigValue& v) {
  return v.vector3();
}

ObstacleScene parse(const ConfigFile& file) {
  ObstacleScene scene;
  scene.file = file.file();
  ConfigMap root = file.root().map();
  if (const std::optional<ConfigValue> s = root.find("source")) {
    scene.source = s->text();
    if (scene.source.empty() || scene.source.size() >= collision::kSourceNameSize)
      s->fail("must be 1.." + std::to_string(collision::kSourceNameSize - 1) + " characters");
  }
  scene.rate_hz = root.number("rate_hz", scene.rate_hz, positive);
  scene.lifetime_s = root.number("lifetime_s", scene.lifetime_s, positive);
  const ConfigList list = root.require("obstacles").list();
  if (list.size() > static_cast<std::size_t>(collision::kMaxObstacles))
    list.value().fail("at most " + std::to_string(collision::kMaxObstacles) + " obstacles");
  std::set<long> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    ConfigMap m = list[i].map();
    ScriptedObstacle s;
    collision::Obstacle& o = s.shape;
    const ConfigValue idv = m.require("id");
    o.id = static_cast<std::uint32_t>(idv.integer(0, 1 << 30));
    if (!ids.insert(o.id).second) idv.fail("duplicate id " + std::to_string(o.id));
    const std::string shape =
        m.choice("shape", "sphere", {"sphere", "capsule", "box", "swept_rectangle"});
    o.shape = shape == "sphere"    ? collision::ObstacleShape::Sphere
              : shape == "capsule" ? collision::ObstacleShape::Capsule
              : shape == "box"     ? collision::ObstacleShape::Box
                                   : collision::ObstacleShape::SweptRectangle;
    if (o.shape != collision::ObstacleShape::Box) o.radius = m.requireNumber("radius", positive);
    if (o.shape == collision::ObstacleShape::Capsule)
      o.half_length = m.requireNumber("half_length", nonNegative);
    if (o.shape == collision::ObstacleShape::Box ||
        o.shape == collision::ObstacleShape::SweptRectangle) {
      const ConfigValue he = m.require("half_extents");
      o.half_extents = he.vector3(nonNegative);
      const int need = o.shape == collision::ObstacleShape::Box ? 3 : 2;
      for (int k = 0; k < need; ++k)
        if (!(o.half_extents[k] > 0.0))
          he.fail("must be > 0 in x, y" + std::string(need == 3 ? ", z" : ""));
    }
    if (const std::optional<ConfigValue> rpy = m.find("rpy")) {
      const Eigen::Vector3d a = rpy->vector3();
      o.oMo.R = (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
                 Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
                    .toRotationMatrix();
    }
    const int motions = m.has("position") + m.has("waypoints") + m.has("pendulum");
    if (motions != 1)
      m.fail("give exactly one of position (static), waypoints, pendulum (got " +
             std::to_string(motions) + ")");
    if (const std::optional<ConfigValue> p = m.find("position")) {
      s.motion = ScriptedObstacle::Motion::Static;
      s.position = vec3(*p);
    } else if (m.has("waypoints")) {
      s.motion = ScriptedObstacle::Motion::Waypoints;
      ConfigMap w = m.section("waypoints");
      const ConfigList pts = w.require("points").list();
      if (pts.size() < 2) pts.value().fail("needs at least 2 points");
      for (std::size_t k = 0; k < pts.size(); ++k) s.points.push_back(vec3(pts[k]));
      for (std::size_t k = 1; k < s.points.size(); ++k)
        if ((s.points[k] - s.points[k - 1]).norm() < 1e-9)
          pts[k].fail("repeats the point before it (a segment of zero length)");
      s.speed = w.requireNumber("speed", positive);
      s.start_s = w.number("start_s", 0.0, nonNegative);
      const std::string mode =
          w.choice("mode", "back_and_forth", {"back_and_forth", "loop", "stop"});
      s.mode = mode == "loop"   ? ScriptedObstacle::Mode::Loop
               : mode == "stop" ? ScriptedObstacle::Mode::Stop
                                : ScriptedObstacle::Mode::BackAndForth;
      w.finish();
    } else {
      s.motion = ScriptedObstacle::Motion::Pendulum;
      ConfigMap pend = m.section("pendulum");
      s.pivot = vec3(pend.require("pivot"));
      s.length = pend.requireNumber("length", positive);
      if (const std::optional<ConfigValue> ax = pend.find("axis")) {
        s.axis = vec3(*ax);
        if (!(s.axis.norm() > 1e-9)) ax->fail("must not be zero");
        s.axis.normalize();
      }
      s.amplitude = pend.requireNumber("amplitude", nonNegative);
      s.period_s = pend.requireNumber("period_s", positive);
      pend.finish();
    }
    m.finish();
    scene.obstacles.push_back(s);
  }
  root.finish();
  return scene;
}

}  // namespace

ObstacleScene loadObstacleScene(const std::string& path) {
  return parse(ConfigFile::load(path));
}

ObstacleScene loadObstacleSceneString(const std::string& yaml, const std::string& source_name) {
  return parse(ConfigFile::parse(yaml, source_name));
}

collision::Obstacle obstacleAt(const ScriptedObstacle& s, double t) {
  collision::Obstacle o = s.shape;
  o.v.setZero();
  o.w.setZero();
  switch (s.motion) {
    case ScriptedObstacle::Motion::Static:
      o.oMo.p = s.position;
      break;
    case ScriptedObstacle::Motion::Waypoints: {
      double total = 0.0;
      for (std::size_t k = 1; k < s.points.size(); ++k)
        total += (s.points[k] - s.points[k - 1]).norm();
      double arc = std::max(0.0, t - s.start_s) * s.speed;  // distance travelled
      double sign = 1.0;
      bool resting = false;
      if (s.mode == ScriptedObstacle::Mode::Stop) {
        resting = arc >= total;
        arc = std::min(arc, total);
      } else if (s.mode == ScriptedObstacle::Mode::Loop) {
        arc = std::fmod(arc, total);
      } else {
        arc = std::fmod(arc, 2.0 * total);
        if (arc > total) {
          arc = 2.0 * total - arc;
          sign = -1.0;
        }
      }
      if (t < s.start_s) resting = true;
      std::size_t k = 1;
      double before = 0.0;
      for (; k + 1 < s.points.size(); ++k) {
        const double len = (s.points[k] - s.points[k - 1]).norm();
        if (arc <= before + len) break;
        before += len;
      }
      const Eigen::Vector3d seg = s.points[k] - s.points[k - 1];
      const double len = seg.norm();
      o.oMo.p = s.points[k - 1] + seg * std::clamp((arc - before) / len, 0.0, 1.0);
      if (!resting) o.v = sign * s.speed * seg / len;
      break;
    }
    case ScriptedObstacle::Motion::Pendulum: {
      const double om = 2.0 * M_PI / s.period_s;
      const double theta = s.amplitude * std::sin(om * t);
      const double theta_dot = s.amplitude * om * std::cos(om * t);
      const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, s.axis).toRotationMatrix();
      o.oMo.p = s.pivot + R * Eigen::Vector3d(0.0, 0.0, -s.length);
      o.oMo.R = R * s.shape.oMo.R;
      o.w = s.axis * theta_dot;
      o.v = o.w.cross(o.oMo.p - s.pivot);
      break;
    }
  }
  return o;
}

void sceneSetAt(const ObstacleScene& scene, double t, collision::ObstacleSet& out) {
  out.source.fill('\0');
  std::memcpy(out.source.data(), scene.source.data(),
              std::min(scene.source.size(), out.source.size() - 1));
  out.source_id = collision::sourceId(scene.source);
  out.lifetime_s = scene.lifetime_s;
  out.n = static_cast<int>(scene.obstacles.size());
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
    out.obstacles[i] = obstacleAt(scene.obstacles[i], t);
}

}  // namespace tauguard::obstacles

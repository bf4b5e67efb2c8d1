#include "scene.hpp"

#include <cmath>
#include <filesystem>
#include <optional>

#include "services/config/config_reader.hpp"

namespace tauguard::controller {

Scene loadScene(const std::string& path, int nv) {
  const ConfigFile file = ConfigFile::load(path);
  ConfigMap top = file.root().map();
  Scene s;
  s.source = path;
  s.name = top.text("name", "scene");
  s.start_delay = top.number("start_delay", s.start_delay, nonNegative);
  s.duration = top.number("duration", s.duration, positive);
  s.repeat = top.boolean("repeat", false);
  if (const std::optional<ConfigValue> controller = top.find("controller")) {
    const std::filesystem::path cp = controller->text();
    if (cp.empty()) controller->fail("must name a controller parameter file");
    const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
    s.controller_config =
        cp.is_absolute() ? cp.string() : (folder / cp).lexically_normal().string();
    if (!std::filesystem::is_regular_file(s.controller_config))
      controller->fail("no such file: '" + cp.string() + "' (resolved against the scene's folder " +
                       folder.string() + ": " + s.controller_config + ")");
  }
  if (const std::optional<ConfigValue> q0 = top.find("q0")) s.q0 = q0->numbers(nv);
  const ConfigValue waypoints = top.require("waypoints");
  if (!waypoints.isList() || waypoints.list().empty())
    waypoints.fail("must be a non-empty list of {offset: [x, y, z], duration: s}");
  const ConfigList list = waypoints.list();
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].isNull()) list[i].fail("must be {offset: [x, y, z], duration: s}");
    ConfigMap ws = list[i].map();
    Waypoint wp;
    wp.duration = ws.requireNumber("duration", positive);
    wp.offset = ws.require("offset").vector3();
    ws.finish();
    s.waypoints.push_back(wp);
  }
  if (s.repeat && !s.waypoints.back().offset.isZero())
    top.require("repeat").fail(
        "the last waypoint must be at offset [0, 0, 0] (back at the start), or the repeating "
        "target would jump");
  top.finish();
  return s;
}

TcpTrajectory::TcpTrajectory(const Scene& scene, const Eigen::Vector3d& p_start,
                             const Eigen::Matrix3d& R_start)
    : start_delay_(scene.start_delay), R_(R_start) {
  points_.push_back(p_start);
  double t = scene.start_delay;
  for (const auto& w : scene.waypoints) {
    t_begin_.push_back(t);
    durations_.push_back(w.duration);
    points_.push_back(p_start + w.offset);
    t += w.duration;
  }
  if (scene.repeat) loop_ = t - scene.start_delay;
}

CartesianTarget TcpTrajectory::at(double t) const {
  CartesianTarget target;
  target.R = R_;
  target.p = points_.front();
  if (loop_ > 0 && t > start_delay_) t = start_delay_ + std::fmod(t - start_delay_, loop_);
  for (std::size_t i = 0; i < durations_.size(); ++i) {
    if (t < t_begin_[i]) break;
    const double tau = std::min((t - t_begin_[i]) / durations_[i], 1.0);
    const Eigen::Vector3d delta = points_[i + 1] - points_[i];
    target.p = points_[i] + delta * (tau * tau * (3.0 - 2.0 * tau));
    target.twist.setZero();
    if (tau < 1.0) target.twist.head<3>() = delta * (6.0 * tau * (1.0 - tau) / durations_[i]);
  }
  return target;
}

}  // namespace tauguard::controller

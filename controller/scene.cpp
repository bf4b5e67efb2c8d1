#include "scene.hpp"

#include <cmath>
#include <filesystem>

#include "services/common/yaml_params.hpp"

namespace tauguard::controller {

Scene loadScene(const std::string& path, int nv) {
  YamlSection top = YamlSection::loadFile(path);
  Scene s;
  s.source = path;
  s.name = top.text("name", "scene");
  s.start_delay = top.number("start_delay", s.start_delay, nonNegative);
  s.duration = top.number("duration", s.duration, positive);
  s.repeat = top.boolean("repeat", false);
  const std::string controller = top.text("controller", "");
  if (!controller.empty()) {
    const std::filesystem::path cp = controller;
    s.controller_config = cp.is_absolute() ? cp.string() : (std::filesystem::path(path).parent_path() / cp).string();
    if (!std::filesystem::exists(s.controller_config)) throw ConfigError(path, "controller", "no such file: " + s.controller_config);
  }
  const YAML::Node q0 = top.raw("q0");
  if (q0) {
    if (!q0.IsSequence()) throw ConfigError(path, "q0", "must be a list of " + std::to_string(nv) + " joint positions");
    for (const auto& v : q0) {
      try {
        s.q0.push_back(v.as<double>());
      } catch (const YAML::Exception&) {
        throw ConfigError(path, "q0", "entries must be numbers");
      }
    }
    if (static_cast<int>(s.q0.size()) != nv)
      throw ConfigError(path, "q0", "must have " + std::to_string(nv) + " entries (the robot's DOF), has " + std::to_string(s.q0.size()));
  }
  const YAML::Node waypoints = top.raw("waypoints");
  if (!waypoints || !waypoints.IsSequence() || waypoints.size() == 0)
    throw ConfigError(path, "waypoints", "missing or empty (a list of {offset: [x, y, z], duration: s})");
  int i = 0;
  for (const auto& w : waypoints) {
    const std::string field = "waypoints[" + std::to_string(i++) + "]";
    YamlSection ws(w, path, field);
    Waypoint wp;
    wp.duration = ws.number("duration", 0.0, positive, true);
    const YAML::Node offset = ws.raw("offset");
    if (!offset || !offset.IsSequence() || offset.size() != 3) throw ConfigError(path, field + ".offset", "must be [x, y, z] in metres");
    for (int k = 0; k < 3; ++k) {
      try {
        wp.offset[k] = offset[k].as<double>();
      } catch (const YAML::Exception&) {
        throw ConfigError(path, field + ".offset", "entries must be numbers");
      }
    }
    if (!wp.offset.allFinite()) throw ConfigError(path, field + ".offset", "must be finite");
    ws.finish();
    s.waypoints.push_back(wp);
  }
  if (s.repeat && !s.waypoints.back().offset.isZero())
    throw ConfigError(path, "repeat", "the last waypoint must be at offset [0, 0, 0] (back at the start), or the repeating target would jump");
  top.finish();
  return s;
}

TcpTrajectory::TcpTrajectory(const Scene& scene, const Eigen::Vector3d& p_start, const Eigen::Matrix3d& R_start)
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

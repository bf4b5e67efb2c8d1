#include "scene.hpp"

#include <cmath>
#include <filesystem>
#include <optional>

#include "controller/controller_core.hpp"
#include "services/config/config_reader.hpp"

namespace tauguard::controller {
namespace {

namespace fs = std::filesystem;

/// \p v names a file relative to \p folder: its absolute, normalised path (it must exist).
std::string existingFile(const ConfigValue& v, const fs::path& folder, const char* what) {
  const fs::path p = v.text();
  if (p.empty()) v.fail(std::string("must name ") + what);
  const std::string resolved =
      p.is_absolute() ? p.lexically_normal().string() : (folder / p).lexically_normal().string();
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec))
    v.fail("no such file: '" + p.string() + "' (resolved against the scene's folder " +
           folder.string() + ": " + resolved + ")");
  return resolved;
}

/// The URDF a collision model file is of: a URDF itself, or the `robot:` of a collision YAML
/// (relative to the YAML's folder, as collision::loadRobot reads it).
std::string urdfOfCollisionModel(const ConfigValue& v, const std::string& collision) {
  if (fs::path(collision).extension() == ".urdf") return collision;
  const ConfigFile file = ConfigFile::load(collision);
  const std::optional<ConfigValue> robot = file.root().map().find("robot");
  if (!robot)
    v.fail("the collision model " + collision +
           " names no URDF (its field `robot`): give robot.urdf as well");
  const fs::path u = robot->text();
  return u.is_absolute() ? u.lexically_normal().string()
                         : (fs::absolute(collision).parent_path() / u).lexically_normal().string();
}

bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

SceneRobot readSceneRobot(const ConfigValue& v, const std::string& scene_path) {
  const fs::path folder = fs::absolute(scene_path).parent_path();
  ConfigMap m = v.map();
  SceneRobot r;
  r.line = v.line();
  const std::optional<ConfigValue> urdf = m.find("urdf");
  const std::optional<ConfigValue> collision = m.find("collision");
  if (const std::optional<ConfigValue> bridge = m.find("bridge"))
    r.bridge = existingFile(*bridge, folder, "a bridge parameter file");
  m.finish();
  if (!urdf && !collision)
    v.fail(
        "must name the robot's urdf, its collision model, or both ({urdf: FILE, collision: "
        "FILE})");
  if (urdf) r.urdf = existingFile(*urdf, folder, "the robot's URDF");
  if (collision) {
    r.collision = existingFile(*collision, folder, "the robot's collision model");
    const std::string of = urdfOfCollisionModel(*collision, r.collision);
    if (!urdf)
      r.urdf = of;
    else if (!sameFile(of, r.urdf))
      collision->fail("the collision model is of " + of + ", not of robot.urdf " + r.urdf);
    std::error_code ec;
    if (!fs::is_regular_file(r.urdf, ec))
      collision->fail("the collision model names the URDF " + r.urdf + ", which does not exist");
  } else {
    r.collision = defaultCollisionModel(r.urdf);
  }
  return r;
}

}  // namespace

SceneRobot loadSceneRobot(const std::string& path) {
  const ConfigFile file = ConfigFile::load(path);
  const std::optional<ConfigValue> robot = file.root().map().find("robot");
  return robot ? readSceneRobot(*robot, path) : SceneRobot{};
}

void checkSceneLinks(const Scene& scene, const model::Model& model) {
  if (!scene.task_link.empty() && model.linkIndex(scene.task_link) < 0)
    throw ConfigError(scene.source, scene.task_line, "task.link",
                      "no link '" + scene.task_link + "' in the robot '" + model.name + "'");
  for (const std::string& link : scene.watch)
    if (model.linkIndex(link) < 0)
      throw ConfigError(scene.source, scene.watch_line, "watch",
                        "no link '" + link + "' in the robot '" + model.name + "'");
}

Scene loadScene(const std::string& path, int nv) {
  const ConfigFile file = ConfigFile::load(path);
  ConfigMap top = file.root().map();
  Scene s;
  s.source = path;
  s.name = top.text("name", "scene");
  s.start_delay = top.number("start_delay", s.start_delay, nonNegative);
  s.duration = top.number("duration", s.duration, positive);
  s.repeat = top.boolean("repeat", false);
  if (const std::optional<ConfigValue> robot = top.find("robot"))
    s.robot = readSceneRobot(*robot, path);
  if (const std::optional<ConfigValue> controller = top.find("controller")) {
    s.controller_config =
        existingFile(*controller, fs::absolute(path).parent_path(), "a controller parameter file");
  }
  if (const std::optional<ConfigValue> q0 = top.find("q0")) s.q0 = q0->numbers(nv);
  if (const std::optional<ConfigValue> watch = top.find("watch")) {
    const ConfigList pair = watch->list();
    if (pair.size() != 2) watch->fail("must be a link pair [LINK_A, LINK_B]");
    s.watch = {pair[0].text(), pair[1].text()};
    s.watch_line = watch->line();
  }
  if (const std::optional<ConfigValue> obstacles = top.find("obstacles")) {
    s.obstacles =
        existingFile(*obstacles, fs::absolute(path).parent_path(), "an obstacle scene file");
    s.obstacles_line = obstacles->line();
  }
  // The task link and its waypoints (`task:`), or only waypoints (the controller file's link).
  std::optional<ConfigMap> task;
  const std::optional<ConfigValue> task_value = top.find("task");
  if (task_value) {
    if (top.has("waypoints"))
      top.require("waypoints")
          .fail(
              "give the waypoints inside `task:` (task: {link: LINK, waypoints: [...]}), not both");
    task = task_value->map();
    const ConfigValue link = task->require("link");
    s.task_link = link.text();
    s.task_line = link.line();
    if (s.task_link.empty()) link.fail("must name the task's link");
  }
  const ConfigValue waypoints = task ? task->require("waypoints") : top.require("waypoints");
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
  if (task) task->finish();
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

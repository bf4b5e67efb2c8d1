#pragma once
/// \file
/// Scripted obstacles for `tauguard obstacles --scene FILE` (issue 14 §4, docs/obstacles.md):
/// static primitives and moving ones (a waypoint path at constant speed, or a swinging
/// pendulum), evaluated at a time t into the set the source publishes, with their velocities.
///
/// Scene file (YAML, read strictly by services/config):
///   source: scripted            # source name (1..31 characters), default "scripted"
///   rate_hz: 100                # publishing rate, > 0
///   lifetime_s: 0.1             # lifetime of each set, > 0 (several periods)
///   obstacles:
///     - id: 1                   # unique, >= 0
///       shape: sphere           # sphere | capsule | box | swept_rectangle
///       radius: 0.1             # sphere, capsule, swept_rectangle
///       half_length: 0.2        # capsule
///       half_extents: [x, y, z] # box; swept_rectangle uses x, y
///       rpy: [r, p, y]          # orientation [rad], default 0
///       # exactly one of:
///       position: [x, y, z]                       # static
///       waypoints: {points: [[x,y,z], ...], speed: 0.3, start_s: 0, mode: back_and_forth}
///                                                 # mode: back_and_forth | loop | stop
///       pendulum: {pivot: [x,y,z], length: 0.5, axis: [0,1,0], amplitude: 0.5, period_s: 2}
/// Waypoints: the obstacle waits at the first point until start_s, then moves along the
/// polyline at `speed` (back_and_forth: returns along it; loop: jumps back to the first point
/// after the last; stop: rests at the last). Pendulum: angle theta(t) = amplitude sin(2 pi t /
/// period) about `axis` through `pivot`; the obstacle hangs `length` below the pivot (along -z
/// at theta = 0) and turns with the rod: w = axis theta'(t), v = w x (position - pivot).

#include <string>
#include <vector>

#include "services/collision/obstacles.hpp"

namespace tauguard::obstacles {

struct ScriptedObstacle {
  collision::Obstacle shape;  ///< id, shape, sizes, base orientation (pose filled at t)
  enum class Motion { Static, Waypoints, Pendulum } motion = Motion::Static;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< static
  std::vector<Eigen::Vector3d> points;                 ///< waypoints
  double speed = 0.0, start_s = 0.0;
  enum class Mode { BackAndForth, Loop, Stop } mode = Mode::BackAndForth;
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitY();
  double length = 0.0, amplitude = 0.0, period_s = 1.0;
};

struct ObstacleScene {
  std::string file;
  std::string source = "scripted";
  double rate_hz = 100.0, lifetime_s = 0.1;
  std::vector<ScriptedObstacle> obstacles;
};

/// \throws tauguard::ConfigError (file, line, field, reason)
ObstacleScene loadObstacleScene(const std::string& path);
ObstacleScene loadObstacleSceneString(const std::string& yaml, const std::string& source_name);

/// The obstacle's pose and velocities at time \p t [s] since the source started.
collision::Obstacle obstacleAt(const ScriptedObstacle& s, double t);

/// The complete set at time \p t (seq and stamp left to the caller).
void sceneSetAt(const ObstacleScene& scene, double t, collision::ObstacleSet& out);

}  // namespace tauguard::obstacles

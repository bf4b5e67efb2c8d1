#pragma once
/// \file
/// A scene: the robot it is for, the initial posture and the trajectory of its task link (the
/// Cartesian task of level b), from YAML (config/scenes/*.yaml, docs/own-robot.md):
///
///   robot: {urdf: FILE, collision: FILE, bridge: FILE}   (paths relative to the scene's folder;
///          at least one of urdf / collision; collision alone: the URDF its `robot:` names;
///          urdf alone: <stem>.collision.yaml beside it, else the URDF's <collision>;
///          bridge: bridge parameters, default config/bridge.yaml). Optional: a scene without it
///          runs on the robot its user names (`tauguard demo --robot`, `run controller --robot`).
///   controller: FILE      law parameters (default config/controller.yaml)
///   q0: [...]             initial posture, model joint order (default: the robot's q = 0)
///   task: {link: LINK, waypoints: [...]}   the task link and its trajectory; the older form,
///          `waypoints:` at the top, moves the controller file's `cartesian.link`.
///   watch: [LINK_A, LINK_B]   the link pair `tauguard demo` watches (default: the one pair the
///          controller projects, else every checked pair)
///   obstacles: FILE       an obstacle scene (apps/obstacles/obstacle_scene.hpp, relative to the
///          scene's folder): `tauguard demo` runs its scripted source beside the system (its
///          content is read, with file, line and field errors, by the obstacle scene loader in
///          apps/: this layer only checks that the file exists)
///
/// Waypoints are offsets from the task link's initial position, each
/// reached with a cubic time scaling s = 3 tau^2 - 2 tau^3 (zero velocity at both ends, peak
/// velocity 1.5 x the mean: the paper's Exp. #2 covers 0.8 m in 2 s at a 0.6 m/s peak); the
/// orientation stays the initial one. Targets are a function of the state's time
/// t = (seq - seq_0) * period, so lockstep runs are reproducible.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "controller/cartesian_impedance.hpp"
#include "services/model/model.hpp"

namespace tauguard::controller {

struct Waypoint {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< from the initial TCP position, world [m]
  double duration = 1.0;                             ///< time to reach it from the previous one [s]
};

/// The robot a scene names (absolute, normalised paths; every one exists).
struct SceneRobot {
  std::string urdf;  ///< "" if the scene names no robot
  std::string
      collision;       ///< collision model (collision::loadRobot form), for server and controller
  std::string bridge;  ///< bridge YAML, "" = config/bridge.yaml
  int line = 0;        ///< line of `robot:` in the scene (0: none)
  bool named() const { return !urdf.empty(); }
};

struct Scene {
  std::string source;
  SceneRobot robot;
  std::string name;
  std::vector<double> q0;    ///< initial posture, model joint order
  double start_delay = 0.5;  ///< hold the initial pose this long first [s]
  std::vector<Waypoint> waypoints;
  double duration = 10.0;  ///< total scene time [s] (demo / experiment length)
  bool repeat = false;     ///< after the last waypoint, start the waypoints again (soak runs)
  std::string
      controller_config;  ///< controller YAML for this scene (absolute path), "" = the default
  std::string task_link;  ///< the Cartesian task's link, "" = the controller file's cartesian.link
  int task_line = 0;      ///< line of `task.link` (0: none)
  std::vector<std::string> watch;  ///< the watched link pair (two names), empty: the default
  int watch_line = 0;
  std::string obstacles;   ///< obstacle scene (absolute, normalised path), "" = none
  int obstacles_line = 0;  ///< line of `obstacles` (0: none)
};

/// \brief Reads and validates a scene (unknown or duplicate keys are errors).
/// \throws tauguard::ConfigError (file, line, field, reason)
Scene loadScene(const std::string& path, int nv);

/// \brief Only the robot a scene names (`robot:`), resolved: to know the model before the scene
/// is read against it. A collision model naming another URDF than `robot.urdf` is an error.
/// \throws tauguard::ConfigError (file, line, field, reason)
SceneRobot loadSceneRobot(const std::string& path);

/// \brief The scene against its robot: the task link and the watched links exist. \throws
/// tauguard::ConfigError
void checkSceneLinks(const Scene& scene, const model::Model& model);

/// The TCP target along a scene's waypoints, anchored at the TCP's initial pose.
class TcpTrajectory {
 public:
  TcpTrajectory(const Scene& scene, const Eigen::Vector3d& p_start, const Eigen::Matrix3d& R_start);
  /// Target at scene time t [s] (holds the last waypoint after the end, or starts the
  /// waypoints again if the scene repeats). No allocation.
  CartesianTarget at(double t) const;

 private:
  std::vector<Eigen::Vector3d> points_;  ///< absolute positions: start, then each waypoint
  std::vector<double> t_begin_, durations_;
  double start_delay_ = 0, loop_ = 0;  ///< loop_ > 0: the waypoints repeat with this period [s]
  Eigen::Matrix3d R_;
};

}  // namespace tauguard::controller

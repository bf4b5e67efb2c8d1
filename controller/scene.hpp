#pragma once
/// \file
/// A scene: initial posture and a TCP trajectory for the Cartesian task, from YAML
/// (config/scenes/*.yaml). Waypoints are offsets from the TCP's initial position, each
/// reached with a cubic time scaling s = 3 tau^2 - 2 tau^3 (zero velocity at both ends, peak
/// velocity 1.5 x the mean: the paper's Exp. #2 covers 0.8 m in 2 s at a 0.6 m/s peak); the
/// orientation stays the initial one. Targets are a function of the state's time
/// t = (seq - seq_0) * period, so lockstep runs are reproducible.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "controller/cartesian_impedance.hpp"

namespace tauguard::controller {

struct Waypoint {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< from the initial TCP position, world [m]
  double duration = 1.0;                             ///< time to reach it from the previous one [s]
};

struct Scene {
  std::string source;
  std::string name;
  std::vector<double> q0;    ///< initial posture, model joint order
  double start_delay = 0.5;  ///< hold the initial pose this long first [s]
  std::vector<Waypoint> waypoints;
  double duration = 10.0;  ///< total scene time [s] (demo / experiment length)
  bool repeat = false;     ///< after the last waypoint, start the waypoints again (soak runs)
  std::string
      controller_config;  ///< controller YAML for this scene (absolute path), "" = the default
};

/// \brief Reads and validates a scene (unknown or duplicate keys are errors).
/// \throws tauguard::ConfigError (file, line, field, reason)
Scene loadScene(const std::string& path, int nv);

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

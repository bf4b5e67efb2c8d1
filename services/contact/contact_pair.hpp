#pragma once
/// \file
/// A contact-point pair: what the collision server reports and the torque law consumes
/// (paper Sec. II-A, Eqs. (3), (4)). Shared by collision_server and controller.

#include <Eigen/Core>

#include <cstdint>

namespace tauguard {

/// Which constraint class a pair belongs to (issue 14): the robot against itself, or the robot
/// against an obstacle of the environment. Each class has its own report capacity and its own
/// law parameters (controller/torque_law.hpp Config::environment).
enum class PairClass : std::uint8_t { Self = 0, Environment = 1 };

struct ContactPair {
  int link_a = -1, link_b = -1;      ///< model link indices of the two volumes' links
  int body_a = -1, body_b = -1;      ///< model body indices (-1: the fixed base)
  int volume_a = -1, volume_b = -1;  ///< collision-model volume indices
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();       ///< x_i, world frame
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();       ///< x_j, world frame
  Eigen::Vector3d point_a_link = Eigen::Vector3d::Zero();  ///< x_i in link_a's frame
  Eigen::Vector3d point_b_link = Eigen::Vector3d::Zero();  ///< x_j in link_b's frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< e, unit, pointing from a to b (Eq. (4))
  double distance = 0.0;  ///< signed distance d_ij [m]; < 0 when the volumes overlap
  // ---- environment pairs (cls == Environment): side a is the robot, side b the obstacle ----
  PairClass cls = PairClass::Self;
  ///< Environment: world velocity of the obstacle's point b [m/s] (zero if immobile); the
  ///< damping acts on the relative velocity e^T (v_b - J_x,a q').
  Eigen::Vector3d velocity_b = Eigen::Vector3d::Zero();
  std::uint64_t source_id = 0;    ///< environment: FNV-1a 64 of the obstacle's source name
  std::uint32_t obstacle_id = 0;  ///< environment: the obstacle's id in its source's set
  ///< Fade factor in [0, 1] of force and activation (1: in full; < 1 while the pair's obstacle
  ///< fades out after it disappeared or its set expired, controller/obstacle_fade.hpp).
  double weight = 1.0;
};

}  // namespace tauguard

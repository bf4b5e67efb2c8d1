#pragma once
/// \file
/// A contact-point pair: what the collision server reports and the torque law consumes
/// (paper Sec. II-A, Eqs. (3), (4)). Shared by collision_server and controller.

#include <Eigen/Core>

namespace tauguard {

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
};

}  // namespace tauguard

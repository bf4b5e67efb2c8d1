#pragma once
/// \file
/// What a receiver of contact pairs needs to know of one collision volume to tell a reported
/// pair that could be true from one that cannot: the link it is fixed to, a sphere in that link's
/// frame that contains it (its reach), and its depth (how far a point of another volume can be
/// inside it).
///
/// Depth: for a swept-sphere volume (a point, segment or rectangle swept by radius r) the signed
/// distance of two volumes is the distance of their cores minus r_a + r_b, so never below
/// -(r_a + r_b); for any other convex volume inside a sphere of radius R, a translation of at
/// most R_a + R_b separates the two (move one along the line of the centres until the spheres
/// part), so its depth is R. A reported distance below -(depth_a + depth_b) is impossible.

#include <Eigen/Core>

namespace tauguard {

struct VolumeReach {
  int link = -1;                                          ///< model link index
  Eigen::Vector3d center_link = Eigen::Vector3d::Zero();  ///< bounding sphere centre, link frame
  double radius = 0.0;  ///< bounding sphere radius [m]: every point of the volume is within it
  double depth = 0.0;   ///< r of a swept-sphere volume, else the bounding radius [m]
};

}  // namespace tauguard

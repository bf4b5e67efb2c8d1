#pragma once
/// \file
/// The receiver's view of a collision model's volumes (services/contact/volume_reach.hpp) for the
/// plausibility of reported pairs (issue 13 §3): each volume's link, its bounding sphere in the
/// link frame, and its depth (the swept radius of an SSV, else the bounding radius; a half-space
/// has no bound).

#include <limits>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "services/contact/volume_reach.hpp"

namespace tauguard::collision {

inline std::vector<VolumeReach> volumeReach(const CollisionModel& cm) {
  std::vector<VolumeReach> out(cm.volumes.size());
  for (std::size_t i = 0; i < cm.volumes.size(); ++i) {
    const Volume& v = cm.volumes[i];
    VolumeReach& r = out[i];
    r.link = v.link;
    if (v.type == VolumeType::Halfspace) {
      r.radius = r.depth = std::numeric_limits<double>::infinity();
      continue;
    }
    r.center_link = v.X_link_volume.act(v.bs_center);
    r.radius = v.bs_radius;
    r.depth = isSsv(v.type) ? v.radius : v.bs_radius;
  }
  return out;
}

}  // namespace tauguard::collision

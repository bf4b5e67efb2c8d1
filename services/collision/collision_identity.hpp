#pragma once
/// \file
/// The collision server's side of the start-up exchange (services/node/identity.hpp): the
/// identity of a collision model, so processes can tell two models apart.

#include "services/collision/collision_model.hpp"
#include "services/node/identity.hpp"

namespace tauguard::collision {

/// FNV-1a 64 of every volume (name, type, link, pose in the link, SSV core, radius, length,
/// half extents, mesh), the checked pairs and the reporting options (d0, z2, margin, n_p).
/// Equal models have equal ids; any change to what is computed or reported changes it.
inline std::uint64_t collisionModelId(const CollisionModel& cm) {
  using node::fnv1a;
  using node::fnv1aValue;
  std::uint64_t h = node::kFnvOffset;
  h = fnv1aValue(cm.volumes.size(), h);
  for (const Volume& v : cm.volumes) {
    h = fnv1aValue(v.name.size(), fnv1a(v.name, h));
    h = fnv1aValue(v.type, h);
    h = fnv1aValue(v.link, h);
    for (int i = 0; i < 3; ++i) {
      h = fnv1aValue(v.X_link_volume.p[i], h);
      for (int j = 0; j < 3; ++j) h = fnv1aValue(v.X_link_volume.R(i, j), h);
    }
    h = fnv1aValue(v.core.n, h);
    for (int c = 0; c < v.core.n && c < 4; ++c)
      for (int i = 0; i < 3; ++i) h = fnv1aValue(v.core.v[c][i], h);
    h = fnv1aValue(v.radius, h);
    h = fnv1aValue(v.length, h);
    for (int i = 0; i < 3; ++i) h = fnv1aValue(v.half_extents[i], h);
    h = fnv1aValue(v.vertices.size(), h);
    for (const auto& p : v.vertices)
      for (int i = 0; i < 3; ++i) h = fnv1aValue(p[i], h);
    h = fnv1aValue(v.faces.size(), h);
    for (int f : v.faces) h = fnv1aValue(f, h);
  }
  h = fnv1aValue(cm.pairs.size(), h);
  for (const VolumePair& p : cm.pairs) h = fnv1aValue(p.b, fnv1aValue(p.a, h));
  h = fnv1aValue(cm.options.d0, h);
  h = fnv1aValue(cm.options.z2, h);
  h = fnv1aValue(cm.options.margin, h);
  h = fnv1aValue(cm.options.max_environment_pairs, h);
  for (const int l : cm.environment_excluded_links) h = fnv1aValue(l, h);
  return fnv1aValue(cm.options.max_pairs, h);
}

/// What this server reports on, for the collision_description topic and the comparisons.
inline node::CollisionIdentity collisionIdentity(const RobotSetup& setup) {
  node::CollisionIdentity c;
  c.robot = node::robotIdentity(setup.model);
  c.source = setup.collision_path.empty() ? setup.urdf_path : setup.collision_path;
  c.model_id = collisionModelId(setup.collision);
  c.reporting_distance = setup.collision.options.reportingDistance();
  c.max_pairs = setup.collision.options.max_pairs;
  return c;
}

}  // namespace tauguard::collision

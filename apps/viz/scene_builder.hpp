#pragma once
/// \file
/// The derived channels of tauguard_viz, in Foxglove's schemas (JSON encoding):
///  - foxglove.FrameTransforms: the world pose of every link at q (forward kinematics);
///  - foxglove.SceneUpdate: the collision volumes placed at q (spheres; capsules as a cylinder
///    and two spheres; boxes; cylinders; swept triangles as their triangle, edge cylinders and
///    vertex spheres; lozenges as the slab over their rectangle, edge cylinders and corner
///    spheres; convex hulls as triangle lists; half-spaces as a 4 m floor plate), and the
///    contact-point pairs as a line list coloured by the pair's activation (green 0 -> red 1),
///    and the environment's obstacles (entity "obstacles": spheres, capsules as a cylinder and
///    two spheres, boxes; a swept rectangle as a lozenge).
/// Pure functions of their inputs (tests/apps/viz check them against the JSON schemas).

#include <cstdint>
#include <string>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "services/collision/obstacles.hpp"
#include "services/model/model.hpp"

namespace tauguard::viz {

/// A contact-point pair to draw: world points and the controller's activation of it (-1: not
/// known, e.g. no controller_status yet or the pair is not among the used ones).
struct PairLine {
  double a[3], b[3];
  double distance;
  double activation;
};

class SceneBuilder {
 public:
  SceneBuilder(const model::Model& model, const collision::CollisionModel& collision);
  /// foxglove.FrameTransforms of every link (parent "world") at \p q, stamped \p time_ns.
  std::string frameTransforms(const Eigen::VectorXd& q, std::uint64_t time_ns);
  /// foxglove.SceneUpdate: entity "volumes" at \p q, entity "pairs" (self and environment
  /// pairs) and entity "obstacles"; \p pairs_source, if not empty, is the pairs entity's
  /// metadata "contact_pairs" (which sample they are).
  std::string sceneUpdate(const Eigen::VectorXd& q, const std::vector<PairLine>& pairs,
                          std::uint64_t time_ns, const std::string& pairs_source = "",
                          const std::vector<collision::Obstacle>& obstacles = {});

 private:
  const model::Model& model_;
  const collision::CollisionModel& collision_;
  model::Data data_;
};

}  // namespace tauguard::viz

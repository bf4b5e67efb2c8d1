#pragma once
/// \file
/// The collision model: convex volumes attached to links and the list of volume pairs to check.
///
/// Sources (DESIGN §4): a YAML collision model (config/robots/<robot>.collision.yaml, format in
/// docs/collision.md), or the URDF's <collision> elements when no YAML is given; pairs disabled by
/// the user in the YAML (`disable_collisions`) or in an SRDF (<disable_collisions link1 link2>, the
/// MoveIt convention).
///
/// Pair list: every pair of volumes on different links, minus
///  - pairs whose links are on the same body (fixed to each other: the distance never changes),
///  - pairs on *adjacent* bodies (one is the parent body of the other, i.e. connected by one
///    movable joint; this includes links fixed to the base against the first bodies),
///  - pairs of disabled links, and half-space against half-space.
/// Pairs are ordered by (a, b) volume index with a < b; a pair's normal points from a to b.
///
/// Model/Data: CollisionModel is constant after loading; the query's buffers live in
/// CollisionData (distance_query.hpp).

#include <string>
#include <utility>
#include <vector>

#include "services/collision/geometry/volume.hpp"
#include "services/config/config_reader.hpp"
#include "services/model/model.hpp"

namespace tauguard::collision {

/// Upper bound on the number of reported pairs (preallocated; = the IDL's contact-pair bound).
constexpr int kMaxReportedPairs = 64;
/// Upper bound on the robot-obstacle pairs per report (= the IDL's MAX_ENVIRONMENT_PAIRS).
constexpr int kMaxEnvironmentPairsInReport = 16;

/// Reporting parameters. A pair is reported when d <= reportingDistance() = max(d0, z2) + margin:
/// beyond max(d0, z2) the law's repulsive force (Eq. (8), zero for d > d0) and its activation
/// (transition shaping, N_des = 1 above z2) are both zero, so a pair entering or leaving the
/// report at reportingDistance() changes nothing in the torque.
struct QueryOptions {
  double d0 = 0.10;      ///< repulsive field range [m] (paper Eq. (7))
  double z2 = 0.13;      ///< end of the activation transition [m] (paper Eq. (38), Table III)
  double margin = 0.02;  ///< extra band [m] so pairs appear in the report before they matter
  int max_pairs = 35;    ///< n_p max, <= kMaxReportedPairs (the paper's 35)
  /// Robot-obstacle pairs per report (a capacity of their own, so obstacles never crowd the
  /// self-collision pairs out), 1..kMaxEnvironmentPairsInReport (YAML
  /// reporting.max_environment_pairs).
  int max_environment_pairs = 16;
  double reportingDistance() const { return std::max(d0, z2) + margin; }
};

struct VolumePair {
  int a = -1, b = -1;  ///< volume indices, a < b
};

struct CollisionModel {
  std::string source;  ///< file(s) it was read from (for messages)
  std::vector<Volume> volumes;
  std::vector<int> volume_body;    ///< model body of each volume (-1: base)
  std::vector<SE3> X_body_volume;  ///< volume frame in its body frame
  std::vector<FclVolume> fcl;      ///< FCL geometry per volume (non-SSV pairs, and reference/bench)
  std::vector<VolumePair> pairs;   ///< checked pairs
  std::vector<std::pair<int, int>>
      disabled_links;  ///< user-disabled link pairs (model link indices)
  /// Links whose volumes are never paired with obstacles (YAML `environment: {exclude_links}`):
  /// obstacles cannot be in an SRDF, so the opt-out is per link (e.g. a link that carries a
  /// tool meant to touch the environment). Model link indices, sorted, unique.
  std::vector<int> environment_excluded_links;
  /// Volumes paired with obstacles: every volume except half-spaces (the floor is environment
  /// itself) and those on environment_excluded_links (finalizeCollisionModel).
  std::vector<int> environment_volumes;
  int candidate_pairs = 0;    ///< volume pairs on different links before exclusions
  int excluded_adjacent = 0;  ///< excluded: same or adjacent bodies
  int excluded_disabled = 0;  ///< excluded: disabled link pairs (YAML / SRDF)
  QueryOptions options;

  /// Index of a volume by name, -1 if absent.
  int volumeIndex(const std::string& name) const;
};

/// \brief Reads a YAML collision model for \p model (volumes, disable_collisions, optional srdf,
/// reporting options) and builds the pair list. Strict (services/config/config_reader.hpp):
/// unknown keys (in every mapping, e.g. `orgin:` in a volume or `disable_colisions:` at the top),
/// duplicate keys and keys a volume type does not take are errors. `robot:` may be present (it
/// must then be a string); the URDF used is \p model.
/// \throws tauguard::ConfigError (file, line, field, reason); STL and SRDF errors too.
CollisionModel loadCollisionYaml(const model::Model& model, const std::string& yaml_path);

/// \brief Collision model from the URDF's <collision> elements (sphere, box, cylinder, capsule,
/// mesh as the convex hull of its vertices); the SRDF with the URDF's stem is read if present.
CollisionModel collisionModelFromUrdf(const model::Model& model, const std::string& urdf_path);

/// Adds the <disable_collisions> of an SRDF file (unknown links are an error).
/// \throws tauguard::ConfigError (file, line of the element, element, reason)
void readSrdfDisabled(const model::Model& model, const std::string& srdf_path, CollisionModel& cm);

/// Resolves bodies and placements, builds FCL geometry and the pair list (after volumes and
/// disabled_links are filled). Called by the loaders; call it again after editing a model by hand.
void finalizeCollisionModel(const model::Model& model, CollisionModel& cm);

/// A robot ready for distance queries.
struct RobotSetup {
  model::Model model;
  CollisionModel collision;
  std::string urdf_path;       ///< URDF used
  std::string collision_path;  ///< YAML used, empty if from the URDF's <collision>
};

/// \brief Loads a robot for the collision engine from \p path:
///  - a `*.yaml` collision model (its `robot:` field names the URDF, relative to the YAML's
///    folder; a missing or broken path is a ConfigError naming `robot`, its line and that folder);
///  - a `*.urdf` (volumes from its <collision> elements; `<stem>.srdf` beside it if present);
///  - a directory: its only `*.collision.yaml`, else its only `*.urdf`;
///  - a bare robot name `NAME`: `config/robots/NAME.collision.yaml` of the source tree.
/// \throws tauguard::ConfigError for the YAML and the path forms; the URDF loader's own errors.
RobotSetup loadRobot(const std::string& path);

}  // namespace tauguard::collision

#pragma once
/// \file
/// What the processes exchange at start-up so that processes that disagree refuse to run
/// (issue 11 §4, README "The system"), and the comparisons, without DDS.
///
/// - The robot: its name, joint names and link names in model order. Link indices travel in
///   contact_pairs and joint order in joint_state, so two processes agree only if both lists
///   are equal. The robot id is FNV-1a 64 of "name\0joint\0...\0\0link\0...\0".
/// - The collision server's report: its collision model (id: FNV-1a 64 of every volume's
///   name, type, link, pose, core, sizes and mesh, the checked pairs and the reporting
///   options), the reporting distance and n_p.
/// - The controller's needs: the robot, and the reach max(d0, z2) up to which the law acts.
///
/// Mismatches (each an error naming both values): the bridge's robot differs from the
/// collision server's or the controller's; the controller's robot differs from the collision
/// server's; the controller's reach exceeds the server's reporting distance (pairs between the
/// two would act with a force but are never reported). The controller's max_pairs below the
/// server's n_p is not a mismatch: the controller truncates continuously (controller_core.hpp).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "services/model/model.hpp"

namespace tauguard::node {

constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
/// FNV-1a 64 of \p bytes, continuing from \p h.
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = kFnvOffset);
/// The same over the object representation of \p v (plain numbers only).
template <typename T>
std::uint64_t fnv1aValue(const T& v, std::uint64_t h) {
  return fnv1a(std::string_view(reinterpret_cast<const char*>(&v), sizeof(T)), h);
}

struct RobotIdentity {
  std::string name;
  std::vector<std::string> joints;  ///< movable joints, model (velocity) order
  std::vector<std::string> links;   ///< model link order
  std::uint64_t id = 0;             ///< robotId(name, joints, links)
};

std::uint64_t robotId(const std::string& name, const std::vector<std::string>& joints,
                      const std::vector<std::string>& links);
RobotIdentity robotIdentity(const model::Model& model);
/// From the fields of a description message (names comma-separated); the id as received.
RobotIdentity robotIdentity(const std::string& name, const std::string& joints,
                            const std::string& links, std::uint64_t id);

/// "a,b,c" and back (names contain no comma: URDF names in this project never do).
std::string joinNames(const std::vector<std::string>& names);
std::vector<std::string> splitNames(const std::string& joined);

struct CollisionIdentity {
  RobotIdentity robot;
  std::string source;               ///< the collision model's file
  std::uint64_t model_id = 0;       ///< hash of volumes, pairs and reporting options
  double reporting_distance = 0.0;  ///< pairs with d <= this are reported [m]
  int max_pairs = 0;                ///< n_p
};

struct ControllerNeeds {
  RobotIdentity robot;
  double reach = 0.0;  ///< max(d0, z2) [m]
  int max_pairs = 0;
};

/// "" if \p a and \p b are the same robot, else a sentence naming both (robot names, joint
/// and link counts, the first joint or link that differs). \p what_a / \p what_b name the
/// sides, e.g. "the bridge's robot", "the collision model's robot".
std::string robotMismatch(const std::string& what_a, const RobotIdentity& a,
                          const std::string& what_b, const RobotIdentity& b);

/// "" if the collision server's report covers the controller's law, else why not (both values).
std::string reachMismatch(const ControllerNeeds& controller, const CollisionIdentity& collision);

/// Every mismatch among what is known (null: not (yet) known), one sentence each: bridge vs
/// collision server, bridge vs controller, controller vs collision server (robot, then reach).
std::vector<std::string> systemMismatches(const RobotIdentity* bridge,
                                          const CollisionIdentity* collision,
                                          const ControllerNeeds* controller);

}  // namespace tauguard::node

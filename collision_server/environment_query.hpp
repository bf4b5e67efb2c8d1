#pragma once
/// \file
/// Robot-obstacle pairs (issue 14, docs/obstacles.md): the environment class of the distance
/// query, run on the volumes computeDistances() placed for the same q (one forward kinematics).
///
/// Steps, the same culling as the self pairs (distance_query.hpp):
///  1. per live obstacle (ObstacleWorld, placed in the world) and robot body: the body's
///     bounding sphere against the obstacle's; a body farther than the reporting distance is
///     skipped with all its volumes;
///  2. per robot volume of the body that the model pairs with obstacles
///     (CollisionModel::environment_volumes: no half-space, no opted-out link): the volume's
///     bounding sphere, then its axis-aligned box against the obstacle's;
///  3. the exact signed distance (obstacleDistance: closed form for sphere, capsule and swept
///     rectangle obstacles against SSV robot volumes, FCL for boxes);
///  4. the max_environment_pairs most critical (smallest d; ties by volume, then obstacle order)
///     into a report of their own: capacity, overflow and cutoff distance separate from the
///     self pairs', so obstacles never take a self pair's slot.
/// The continuity argument of distance_query.hpp holds as is: a pair enters and leaves at the
/// reporting distance (zero force and activation), or through truncation, covered by
/// cutoff_distance.
///
/// Real time: EnvironmentData is sized once (every environment volume against every obstacle
/// slot); computeEnvironmentDistances() does not allocate for sphere, capsule and swept
/// rectangle obstacles against SSV volumes (test EnvironmentQuery.NoHeapAllocation).

#include <array>
#include <vector>

#include "collision_server/distance_query.hpp"
#include "services/collision/obstacles.hpp"

namespace tauguard::collision {

struct EnvironmentReport {
  std::array<ContactPair, kMaxEnvironmentPairsInReport> pairs;  ///< most critical first
  std::array<int, kMaxEnvironmentPairsInReport> obstacle{};     ///< pair's index in the world
  int num_pairs = 0;
  int in_range = 0;       ///< robot-obstacle pairs with d <= reporting distance
  int overflow = 0;       ///< in_range - num_pairs
  int exact_checked = 0;  ///< pairs that passed the bounding tests
  int obstacles = 0;      ///< live obstacles queried
  double reporting_distance = 0.0;
  double cutoff_distance = 0.0;  ///< most critical pair left out (reporting distance if none)
};

struct EnvironmentData {
  explicit EnvironmentData(const CollisionModel& cm);

  /// Environment volumes grouped by body: body k (index body + 1, 0 = base) owns
  /// body_volumes[body_begin[k], body_begin[k + 1]).
  std::vector<int> body_begin, body_volumes;
  std::vector<int> bodies;  ///< the bodies k that own environment volumes (the culling's loop)
  /// Per query, the bounding spheres of those bodies as plain arrays (centre x, y, z, radius),
  /// and per obstacle each one's squared gap: a loop the compiler vectorizes.
  std::vector<double> body_x, body_y, body_z, body_r, body_gap;
  struct Candidate {
    int volume = -1, obstacle = -1;
    SsvResult result;
  };
  std::vector<Candidate> candidates;  ///< capacity: environment volumes x obstacle slots
  struct SortKey {
    std::uint64_t key;
    int tie, candidate;
  };
  std::vector<SortKey> order;
  /// Per obstacle: the bodies, then the volumes that passed the bounding tests (written without
  /// branches on the test outcome: random scenes made those branches unpredictable).
  std::vector<int> body_pass, volume_pass;
  EnvironmentReport report;
};

/// \brief The environment class at the volumes \p self placed (computeDistances of the same q
/// ran on \p self): robot volume vs every live obstacle of \p world.
/// \return env.report
const EnvironmentReport& computeEnvironmentDistances(const CollisionModel& cm,
                                                     const CollisionData& self,
                                                     const ObstacleWorld& world,
                                                     EnvironmentData& env);

}  // namespace tauguard::collision

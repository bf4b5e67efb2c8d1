#pragma once
/// \file
/// The distance query: for a configuration q, the n_p most critical contact-point pairs.
///
/// Steps (DESIGN §4, paper Sec. II-D):
///  1. forward kinematics of the robot model, then of every volume (world pose, world SSV core);
///  2. a bounding-sphere test per checked pair: ||c_a - c_b|| - R_a - R_b (or the sphere's height
///     over a half-space) is a lower bound of d; pairs with a bound > reportingDistance() skip
///     the exact computation;
///  3. the exact signed distance, points and normal for the rest (closed forms for SSVs and
///     half-spaces, FCL for box / cylinder / convex; conventions of geometry/ssv_distance.hpp);
///  4. the pairs with d <= reportingDistance(), most critical (smallest d) first, at most
///     options.max_pairs of them; the rest is counted in `overflow`.
///
/// Continuity. Inside the reporting distance every pair's d, points and normal are continuous in
/// q (closed-form points are the middle of the closest set where it is not unique). A pair enters
/// or leaves the report only (a) at d = reportingDistance() > max(d0, z2), where its repulsive
/// force and its activation are zero, or (b) through n_p truncation when overflow > 0. For (b)
/// the report carries `cutoff_distance`, the distance of the most critical pair left out
/// (reportingDistance() when none is): it is continuous in q (an order statistic of continuous
/// functions) and every reported pair has d <= cutoff_distance. A controller that evaluates its
/// force and activation at d + (reportingDistance() - cutoff_distance) (a shift that is 0 without
/// overflow) sees every pair enter and leave at the zero of its force, so nothing jumps even
/// under truncation; the price is less repulsion while overflowing, which `overflow` reports.
///
/// Real time: CollisionData is sized once; computeDistances() does not allocate for SSV and
/// half-space volumes (proved by tests/collision_server/test_distance_query.cpp). Box, cylinder
/// and convex volumes go through FCL, which allocates a solver per call.

#include <array>
#include <cstdint>
#include <vector>

#include "services/collision/collision_model.hpp"
#include "services/collision/pair_geometry.hpp"
#include "services/contact/contact_pair.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::collision {

/// What the query reports.
struct DistanceReport {
  std::array<ContactPair, kMaxReportedPairs> pairs;  ///< [0, num_pairs): most critical first
  int num_pairs = 0;                                 ///< reported pairs, <= options.max_pairs
  int in_range = 0;                 ///< pairs with d <= reporting_distance (reported or not)
  int overflow = 0;                 ///< in_range - num_pairs: pairs in range left out by n_p
  int exact_checked = 0;            ///< pairs that passed the bounding test
  double reporting_distance = 0.0;  ///< max(d0, z2) + margin [m]
  double cutoff_distance =
      0.0;  ///< distance of the most critical pair left out (reporting_distance if none)
};

/// Every buffer the query writes, sized once from the models, and the query's acceleration
/// layout (built from \p cm at construction: rebuild the data after editing cm.pairs or volumes).
struct CollisionData {
  CollisionData(const model::Model& model, const CollisionModel& cm);

  model::Data kin;                   ///< robot kinematics (forwardKinematics)
  std::vector<PlacedVolume> placed;  ///< per volume: world pose, world core, bounding centre
  struct Candidate {
    int pair = -1;
    SsvResult result;
  };
  std::vector<Candidate>
      candidates;  ///< [0, num_candidates): pairs in range (unordered); capacity = checked pairs
  int num_candidates = 0;
  DistanceReport report;

  // ---- acceleration layout (step 2) ----
  /// Checked pairs grouped by body pair: a group is skipped as a whole when the bodies'
  /// bounding spheres are farther apart than the reporting distance (a lower bound of every
  /// pair distance in it), before the per-volume bounding spheres are tested.
  struct PairGroup {
    int body_a = -1,
        body_b = -1;         ///< bodies (-1: base); body_b is the other body for half-space groups
    int halfspace = -1;      ///< half-space volume of every pair in the group, -1 if none
    int begin = 0, end = 0;  ///< range in group_pairs
    double limit = 0.0;      ///< body spheres' culling distance: reporting distance + R_a + R_b
  };
  struct GroupPair {
    int pair = -1;            ///< index in cm.pairs
    int a = -1, b = -1;       ///< volumes (for half-space groups: b = the non-half-space volume)
    double radius_sum = 0.0;  ///< R_a + R_b (half-space groups: R_b)
  };
  std::vector<PairGroup> groups;
  std::vector<GroupPair> group_pairs;
  std::vector<Vec3> body_center;    ///< per body + 1 (index 0 = base): bounding centre, body frame
  std::vector<double> body_radius;  ///< bounding radius [m] (-1: no SSV volume on the body)
  std::vector<Vec3> body_center_world;  ///< per query
  std::vector<Eigen::Vector4d>
      bs_world;  ///< per volume: world bounding centre (xyz) and radius (w)
  std::vector<Eigen::Vector4d> box_lo,
      box_hi;  ///< per volume: world axis-aligned bounding box (xyz)
  struct SortKey {
    std::uint64_t key;  ///< the distance's bits mapped so that integer order = double order
    int pair, candidate;
  };
  std::vector<SortKey> order;  ///< candidates' sort keys (small, cheap to sort)
};

/// \brief The full query: forward kinematics at \p q, then placeVolumes and the pair distances.
/// \param q configuration, size model.nv
/// \return data.report
const DistanceReport& computeDistances(const model::Model& model, const CollisionModel& cm,
                                       CollisionData& data,
                                       const Eigen::Ref<const model::VectorX>& q);

/// Same, when data.kin already holds the forward kinematics of the current q.
const DistanceReport& computeDistancesFromKinematics(const model::Model& model,
                                                     const CollisionModel& cm, CollisionData& data);

/// Signed distance of one checked pair after the volumes are placed (used by tests / tools).
SsvResult pairDistance(const CollisionModel& cm, const CollisionData& data, const VolumePair& pair);

}  // namespace tauguard::collision

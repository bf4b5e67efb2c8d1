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
#include <vector>

#include "collision_server/collision_model.hpp"
#include "services/contact/contact_pair.hpp"
#include "services/model/kinematics.hpp"

namespace tauguard::collision {

/// What the query reports.
struct DistanceReport {
  std::array<ContactPair, kMaxReportedPairs> pairs;  ///< [0, num_pairs): most critical first
  int num_pairs = 0;            ///< reported pairs, <= options.max_pairs
  int in_range = 0;             ///< pairs with d <= reporting_distance (reported or not)
  int overflow = 0;             ///< in_range - num_pairs: pairs in range left out by n_p
  int exact_checked = 0;        ///< pairs that passed the bounding test
  double reporting_distance = 0.0;  ///< max(d0, z2) + margin [m]
  double cutoff_distance = 0.0;     ///< distance of the most critical pair left out (reporting_distance if none)
};

/// Every buffer the query writes, sized once from the models.
struct CollisionData {
  CollisionData(const model::Model& model, const CollisionModel& cm);

  model::Data kin;                      ///< robot kinematics (forwardKinematics)
  std::vector<PlacedVolume> placed;     ///< per volume: world pose, world core, bounding centre
  struct Candidate {
    int pair = -1;
    SsvResult result;
  };
  std::vector<Candidate> candidates;    ///< capacity = number of checked pairs
  int num_candidates = 0;
  DistanceReport report;
};

/// \brief The full query: forward kinematics at \p q, then placeVolumes and the pair distances.
/// \param q configuration, size model.nv
/// \return data.report
const DistanceReport& computeDistances(const model::Model& model, const CollisionModel& cm, CollisionData& data,
                                       const Eigen::Ref<const model::VectorX>& q);

/// Same, when data.kin already holds the forward kinematics of the current q.
const DistanceReport& computeDistancesFromKinematics(const model::Model& model, const CollisionModel& cm,
                                                     CollisionData& data);

/// Signed distance of one checked pair after the volumes are placed (used by tests / tools).
SsvResult pairDistance(const CollisionModel& cm, const CollisionData& data, const VolumePair& pair);

}  // namespace tauguard::collision

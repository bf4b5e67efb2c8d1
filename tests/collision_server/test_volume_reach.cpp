// collision::volumeReach (services/collision/volume_reach.hpp), the bounds the controller's
// ContactIntake holds reported pairs to (issue 13 §3), against the collision engine itself:
// over random configurations of justin19 (seeded), overlapping ones included, every pair the
// query reports has its distance >= -(depth_a + depth_b) and its link-frame points within the
// volumes' bounding spheres. A -10 m distance is below every bound but a half-space's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collision_server/distance_query.hpp"
#include "services/collision/volume_reach.hpp"

namespace tauguard::collision {
namespace {

TEST(VolumeReach, EveryPairTheQueryReportsIsWithinTheBounds) {
  const RobotSetup robot = loadRobot("justin19");
  const std::vector<VolumeReach> reach = volumeReach(robot.collision);
  ASSERT_EQ(reach.size(), robot.collision.volumes.size());
  CollisionData data(robot.model, robot.collision);
  std::mt19937 rng(13);
  model::VectorX q(robot.model.nv);
  long pairs = 0, overlapping = 0;
  double tightest = 1e9;  // smallest margin d + depth_a + depth_b seen
  for (int sample = 0; sample < 3000; ++sample) {
    for (int k = 0; k < robot.model.nv; ++k) {
      const auto& j = robot.model.joints[static_cast<std::size_t>(k)];
      std::uniform_real_distribution<double> u(j.continuous ? -3.14 : j.lower,
                                               j.continuous ? 3.14 : j.upper);
      q[k] = u(rng);
    }
    const DistanceReport& rep = computeDistances(robot.model, robot.collision, data, q);
    for (int p = 0; p < rep.num_pairs; ++p) {
      const ContactPair& c = rep.pairs[static_cast<std::size_t>(p)];
      const VolumeReach& a = reach[static_cast<std::size_t>(c.volume_a)];
      const VolumeReach& b = reach[static_cast<std::size_t>(c.volume_b)];
      ++pairs;
      overlapping += c.distance < 0;
      EXPECT_EQ(a.link, c.link_a);
      EXPECT_EQ(b.link, c.link_b);
      EXPECT_GE(c.distance, -(a.depth + b.depth) - 1e-9)
          << robot.collision.volumes[static_cast<std::size_t>(c.volume_a)].name << " - "
          << robot.collision.volumes[static_cast<std::size_t>(c.volume_b)].name;
      EXPECT_LE((c.point_a_link - a.center_link).norm(), a.radius + 1e-9);
      EXPECT_LE((c.point_b_link - b.center_link).norm(), b.radius + 1e-9);
      // A half-space bounds nothing (a body may sink into it without limit); every other pair
      // rules out the -10 m report.
      if (std::isfinite(a.depth) && std::isfinite(b.depth)) {
        EXPECT_LT(-10.0, -(a.depth + b.depth));
        tightest = std::min(tightest, c.distance + a.depth + b.depth);
      }
    }
  }
  std::printf("%ld reported pairs, %ld overlapping; tightest distance bound margin %.4f m\n", pairs,
              overlapping, tightest);
  EXPECT_GT(overlapping, 0) << "no overlapping pair sampled: the depth bound was not exercised";
}

}  // namespace
}  // namespace tauguard::collision

// The distance query: agreement with brute force, ordering / overflow / cutoff, link-frame
// points, finite-difference check of d(q) against e^T (J_b - J_a), no heap allocation,
// continuity along a path.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "tests/support/robots.hpp"

#include <cstdlib>
#include <random>

#include "collision_server/distance_query.hpp"
#include "services/model/kinematics.hpp"
#include "tests/support/alloc_counter.hpp"

namespace tc = tauguard::collision;
namespace tgm = tauguard::model;

namespace {

const std::string kPanda =
    std::string(TAUGUARD_SOURCE_DIR) + "/tests/services/collision/data/panda.collision.yaml";
const std::string kJustin =
    std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.collision.yaml";

/// Robots to run every query test on: the Panda test model (its URDF is a third-party one of
/// ../shared/robots: left out, with a line saying so, in a clone without it) and the default
/// robot (whose files must exist: a missing one makes loadRobot throw and the test fail).
std::vector<std::string> robots() {
  if (!std::filesystem::exists(::tauguard::test::sharedPanda())) {
    std::printf("Panda left out: %s not present (a clone without ../shared)\n",
                ::tauguard::test::sharedPanda().c_str());
    return {kJustin};
  }
  return {kPanda, kJustin};
}

tgm::VectorX randomQ(const tgm::Model& m, std::mt19937_64& gen, double shrink = 1.0) {
  tgm::VectorX q(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const tgm::JointInfo& j = m.joints[k];
    double lo = std::isfinite(j.lower) ? j.lower : -M_PI,
           hi = std::isfinite(j.upper) ? j.upper : M_PI;
    if (hi <= lo) {
      lo = -1.0;
      hi = 1.0;
    }
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo) * shrink;
    q[k] = std::uniform_real_distribution<double>(mid - half, mid + half)(gen);
  }
  return q;
}

}  // namespace

TEST(DistanceQuery, MatchesBruteForceAndIsOrdered) {
  for (const std::string& path : robots()) {
    const tc::RobotSetup r = tc::loadRobot(path);
    tc::CollisionData data(r.model, r.collision);
    std::mt19937_64 gen(7);
    int total_reported = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const tgm::VectorX q = randomQ(r.model, gen);
      const tc::DistanceReport& rep = tc::computeDistances(r.model, r.collision, data, q);
      // Brute force: exact distance of every pair.
      std::vector<std::pair<double, int>> all;
      for (std::size_t k = 0; k < r.collision.pairs.size(); ++k) {
        const tc::SsvResult d = tc::pairDistance(r.collision, data, r.collision.pairs[k]);
        if (d.distance <= rep.reporting_distance) all.emplace_back(d.distance, static_cast<int>(k));
      }
      std::sort(all.begin(), all.end());
      ASSERT_EQ(rep.in_range, static_cast<int>(all.size())) << path;
      ASSERT_EQ(rep.num_pairs, std::min<int>(all.size(), r.collision.options.max_pairs));
      ASSERT_EQ(rep.overflow, rep.in_range - rep.num_pairs);
      for (int i = 0; i < rep.num_pairs; ++i) {
        const tauguard::ContactPair& p = rep.pairs[i];
        ASSERT_NEAR(p.distance, all[i].first, 1e-15);
        if (i > 0) {
          ASSERT_LE(rep.pairs[i - 1].distance, p.distance);
        }
        ASSERT_LE(p.distance, rep.cutoff_distance);
        // Conventions: unit normal a -> b, x_b - x_a = d e, link-frame points consistent.
        ASSERT_NEAR(p.normal.norm(), 1.0, 1e-12);
        ASSERT_LT((p.point_b - p.point_a - p.distance * p.normal).norm(), 1e-12);
        ASSERT_LT(
            (tgm::pointPosition(r.model, data.kin, p.link_a, p.point_a_link) - p.point_a).norm(),
            1e-12);
        ASSERT_LT(
            (tgm::pointPosition(r.model, data.kin, p.link_b, p.point_b_link) - p.point_b).norm(),
            1e-12);
        ASSERT_EQ(p.body_a, r.model.links[p.link_a].body);
        ASSERT_EQ(p.body_b, r.model.links[p.link_b].body);
      }
      total_reported += rep.num_pairs;
    }
    EXPECT_GT(total_reported, 100) << path;  // the random configurations do come close
  }
}

TEST(DistanceQuery, TruncationOverflowAndCutoff) {
  TAUGUARD_SKIP_WITHOUT_SHARED(::tauguard::test::sharedPanda());
  tc::RobotSetup r = tc::loadRobot(kPanda);
  r.collision.options.max_pairs = 2;
  r.collision.options.margin = 0.5;  // many pairs in range
  tc::CollisionData data(r.model, r.collision);
  const tgm::VectorX q = tgm::VectorX::Zero(r.model.nv);
  const tc::DistanceReport& rep = tc::computeDistances(r.model, r.collision, data, q);
  ASSERT_GT(rep.in_range, 2);
  EXPECT_EQ(rep.num_pairs, 2);
  EXPECT_EQ(rep.overflow, rep.in_range - 2);
  EXPECT_LE(rep.pairs[1].distance, rep.cutoff_distance);
  EXPECT_LT(rep.cutoff_distance, rep.reporting_distance);
}

// d_ij(q) is differentiable with gradient e^T (J_x,b - J_x,a), using only the joints after the
// branch-off point (paper Eq. (5)); central differences through the robot model.
TEST(DistanceQuery, FiniteDifferenceOfDistanceMatchesJacobian) {
  for (const std::string& path : robots()) {
    const tc::RobotSetup r = tc::loadRobot(path);
    const tgm::Model& m = r.model;
    tc::CollisionData data(m, r.collision), data_fd(m, r.collision);
    std::mt19937_64 gen(11);
    int checked = 0;
    for (int trial = 0; trial < 200 && checked < 300; ++trial) {
      const tgm::VectorX q = randomQ(m, gen);
      const tc::DistanceReport rep = tc::computeDistances(m, r.collision, data, q);
      for (int i = 0; i < rep.num_pairs; ++i) {
        const tauguard::ContactPair& p = rep.pairs[i];
        tc::VolumePair vp{p.volume_a, p.volume_b};
        Eigen::RowVectorXd J = Eigen::RowVectorXd::Zero(m.nv);
        const int branch = m.branchOff(p.body_a, p.body_b);
        if (p.body_b >= 0)
          tgm::addDirectionalJacobian(m, data.kin, p.body_b, p.point_b, p.normal, +1.0, J, branch);
        if (p.body_a >= 0)
          tgm::addDirectionalJacobian(m, data.kin, p.body_a, p.point_a, p.normal, -1.0, J, branch);
        const double eps = 1e-6;
        for (int k = 0; k < m.nv; ++k) {
          tgm::VectorX qp = q, qm = q;
          qp[k] += eps;
          qm[k] -= eps;
          tgm::forwardKinematics(m, data_fd.kin, qp);
          tc::computeDistancesFromKinematics(m, r.collision, data_fd);
          const double dp = tc::pairDistance(r.collision, data_fd, vp).distance;
          tgm::forwardKinematics(m, data_fd.kin, qm);
          tc::computeDistancesFromKinematics(m, r.collision, data_fd);
          const double dm = tc::pairDistance(r.collision, data_fd, vp).distance;
          const double fd = (dp - dm) / (2 * eps);
          ASSERT_NEAR(J[k], fd, 1e-5 * std::max(1.0, std::abs(fd)))
              << path << " pair " << r.collision.volumes[p.volume_a].name << "-"
              << r.collision.volumes[p.volume_b].name << " joint " << m.joints[k].name
              << " d=" << p.distance;
          // Shared joints (up to the branch-off) cannot change d: e^T (J_b - J_a) vanishes there.
          if (branch >= 0 && m.isAncestor(k, branch)) {
            ASSERT_EQ(J[k], 0.0);
          }
        }
        ++checked;
      }
    }
    EXPECT_GT(checked, 50) << path;
    std::printf("%s: %d pairs checked by finite differences\n", path.c_str(), checked);
  }
}

TEST(DistanceQuery, NoHeapAllocationAfterSetup) {
  for (const std::string& path : robots()) {
    const tc::RobotSetup r = tc::loadRobot(path);
    tc::CollisionData data(r.model, r.collision);
    std::mt19937_64 gen(3);
    std::vector<tgm::VectorX> qs;
    for (int i = 0; i < 200; ++i) qs.push_back(randomQ(r.model, gen));
    int reported = 0;
    tauguard::test::AllocationCounter::start();
    for (const tgm::VectorX& q : qs)
      reported += tc::computeDistances(r.model, r.collision, data, q).num_pairs;
    const long allocations = tauguard::test::AllocationCounter::stop();
    EXPECT_EQ(allocations, 0) << path;
    EXPECT_GT(reported, 0);
    // The counter sees malloc-level allocations (here: a copy of the collision data).
    tauguard::test::AllocationCounter::start();
    auto* probe = new tc::CollisionData(r.model, r.collision);
    const long probe_allocations = tauguard::test::AllocationCounter::stop();
    delete probe;
    EXPECT_GT(probe_allocations, 0);
  }
}

// Along a smooth joint path, a reported pair's distance and points move continuously, and
// pairs enter or leave the report only near the reporting distance.
TEST(DistanceQuery, ContinuityAlongAPath) {
  for (const std::string& path : robots()) {
    const tc::RobotSetup r = tc::loadRobot(path);
    tc::CollisionData data(r.model, r.collision);
    std::mt19937_64 gen(5);
    const tgm::VectorX q0 = randomQ(r.model, gen, 0.8), q1 = randomQ(r.model, gen, 0.8);
    const int steps = 4000;
    std::vector<std::pair<int, int>> prev_keys;
    std::vector<tauguard::ContactPair> prev;
    double max_jump = 0.0, worst_entry = 1e9;
    for (int s = 0; s <= steps; ++s) {
      const tgm::VectorX q = q0 + (q1 - q0) * (double(s) / steps);
      const tc::DistanceReport& rep = tc::computeDistances(r.model, r.collision, data, q);
      ASSERT_EQ(rep.overflow, 0) << "path test assumes no truncation";
      std::vector<tauguard::ContactPair> cur(rep.pairs.begin(), rep.pairs.begin() + rep.num_pairs);
      for (const auto& c : cur) {
        bool found = false;
        for (const auto& p : prev) {
          if (p.volume_a == c.volume_a && p.volume_b == c.volume_b) {
            found = true;
            max_jump = std::max({max_jump, std::abs(p.distance - c.distance)});
          }
        }
        if (!found && s > 0) worst_entry = std::min(worst_entry, c.distance);
      }
      prev = cur;
    }
    const double step_len = (q1 - q0).norm() / steps;
    EXPECT_LT(max_jump, 5.0 * step_len) << path;  // |dd/dq| <= lever arm (~1-2 m)
    if (worst_entry < 1e9) {
      EXPECT_GT(worst_entry, r.collision.options.reportingDistance() - 5.0 * step_len) << path;
    }
  }
}

// Robot-obstacle pairs (issue 14): distances, points and normals against FCL on random poses,
// the query against brute force (capacity, overflow and cutoff of their own), the per-link
// opt-out, finite differences of d(q), expired and refused sets, no heap allocation.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <random>

#include "collision_server/environment_query.hpp"
#include "services/collision/pair_geometry.hpp"
#include "services/model/kinematics.hpp"
#include "tests/support/alloc_counter.hpp"

namespace tc = tauguard::collision;
namespace tgm = tauguard::model;

namespace {

const std::string kJustin =
    std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.collision.yaml";

tgm::VectorX randomQ(const tgm::Model& m, std::mt19937_64& gen) {
  tgm::VectorX q(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const tgm::JointInfo& j = m.joints[k];
    const double lo = std::isfinite(j.lower) ? j.lower : -M_PI,
                 hi = std::isfinite(j.upper) ? j.upper : M_PI;
    q[k] = std::uniform_real_distribution<double>(lo, hi)(gen);
  }
  return q;
}

/// A random primitive around the robot (within ~1 m of its torso), random orientation.
tc::Obstacle randomObstacle(std::mt19937_64& gen, std::uint32_t id, tc::ObstacleShape shape) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.02, 0.25);
  tc::Obstacle o;
  o.id = id;
  o.shape = shape;
  o.oMo.p = Eigen::Vector3d(0.6 * u(gen), 0.8 * u(gen), 1.0 + 0.6 * u(gen));
  o.oMo.R = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
  o.radius = s(gen);
  o.half_length = s(gen);
  o.half_extents = Eigen::Vector3d(s(gen), s(gen), s(gen));
  if (shape == tc::ObstacleShape::Box) o.radius = 0.0;
  o.v = 0.3 * Eigen::Vector3d(u(gen), u(gen), u(gen));
  o.w = Eigen::Vector3d(u(gen), u(gen), u(gen));
  return o;
}

/// The reference FCL shape of a primitive, built from the published fields alone: sphere and
/// capsule as FCL's, box as FCL's box, the swept rectangle as a flat 4-vertex convex polytope
/// (one polytope, not our two triangles) with the radius subtracted from the distance.
tc::FclVolume referenceFcl(const tc::Obstacle& o) {
  tc::FclVolume f;
  switch (o.shape) {
    case tc::ObstacleShape::Sphere:
      f.geometry = std::make_shared<fcl::Sphered>(o.radius);
      break;
    case tc::ObstacleShape::Capsule:
      f.geometry = std::make_shared<fcl::Capsuled>(o.radius, 2.0 * o.half_length);
      break;
    case tc::ObstacleShape::Box:
      f.geometry = std::make_shared<fcl::Boxd>(2.0 * o.half_extents);
      break;
    case tc::ObstacleShape::SweptRectangle: {
      const double hx = o.half_extents.x(), hy = o.half_extents.y();
      f.geometry = std::make_shared<fcl::Convexd>(
          std::make_shared<std::vector<fcl::Vector3d>>(std::vector<fcl::Vector3d>{
              {-hx, -hy, 0.0}, {hx, -hy, 0.0}, {hx, hy, 0.0}, {-hx, hy, 0.0}}),
          2, std::make_shared<std::vector<int>>(std::vector<int>{4, 0, 1, 2, 3, 4, 0, 3, 2, 1}));
      f.extra_radius = o.radius;
      break;
    }
  }
  f.geometry->computeLocalAABB();
  return f;
}

tc::ObstacleSet makeSet(const char* source, double lifetime) {
  tc::ObstacleSet set;
  std::strncpy(set.source.data(), source, set.source.size() - 1);
  set.lifetime_s = lifetime;
  return set;
}

const tc::ObstacleShape kShapes[] = {tc::ObstacleShape::Sphere, tc::ObstacleShape::Capsule,
                                     tc::ObstacleShape::Box, tc::ObstacleShape::SweptRectangle};

}  // namespace

TEST(EnvironmentQuery, DistancesPointsAndNormalsAgreeWithFcl) {
  const tc::RobotSetup r = tc::loadRobot(kJustin);
  tc::CollisionData data(r.model, r.collision);
  std::mt19937_64 gen(14);
  int compared[4] = {0, 0, 0, 0};
  double max_dd = 0.0, max_dp = 0.0, max_de = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    tc::computeDistances(r.model, r.collision, data, randomQ(r.model, gen));
    for (int s = 0; s < 4; ++s) {
      const tc::Obstacle o = randomObstacle(gen, 1, kShapes[s]);
      tc::PlacedObstacle po;
      tc::placeObstacle(o, po);
      tc::PlacedVolume pref;
      pref.oMv = o.oMo;
      const tc::FclVolume fref = referenceFcl(o);
      for (int v : r.collision.environment_volumes) {
        const auto uv = static_cast<std::size_t>(v);
        const tc::SsvResult ours =
            tc::obstacleDistance(r.collision.volumes[uv], data.placed[uv], r.collision.fcl[uv], po);
        const tc::SsvResult ref =
            tc::fclVolumeDistance(data.placed[uv], r.collision.fcl[uv], pref, fref);
        if (ref.distance < 2e-3) continue;  // EPA (penetration) is not a reference here
        ++compared[s];
        max_dd = std::max(max_dd, std::abs(ours.distance - ref.distance));
        EXPECT_NEAR(ours.distance, ref.distance, 5e-5) << "shape " << s << " volume " << v;
        // Conventions: unit normal robot -> obstacle, x_b - x_a = d e.
        EXPECT_NEAR(ours.normal.norm(), 1.0, 1e-12);
        EXPECT_LT((ours.x_b - ours.x_a - ours.distance * ours.normal).norm(), 1e-9);
        // Witness points: where the closest points are unique (every pair but parallel
        // flat faces), FCL's agree; with ties both lie at the same distance: compare the
        // distance each of our points has to the other volume instead of the points.
        const double dp = std::max((ours.x_a - ref.x_a).norm(), (ours.x_b - ref.x_b).norm());
        if (dp > 1e-3) {
          // Our x_b lies on the obstacle's surface: its distance to the robot volume is d.
          tc::Volume probe;
          probe.type = tc::VolumeType::Sphere;
          probe.radius = 0.0;
          probe.finalize();
          tc::PlacedVolume pp;
          tc::placeVolumeFrame(probe, tgm::SE3{Eigen::Matrix3d::Identity(), ours.x_b}, pp);
          const tc::SsvResult to_robot = tc::volumeDistance(
              probe, pp, r.collision.volumes[uv], data.placed[uv], nullptr, &r.collision.fcl[uv]);
          EXPECT_NEAR(to_robot.distance, ours.distance, 1e-4);
        } else {
          max_dp = std::max(max_dp, dp);
          max_de = std::max(max_de, (ours.normal - ref.normal).norm());
          EXPECT_LT((ours.normal - ref.normal).norm(), 2e-2 + 1e-3 / ref.distance);
        }
      }
    }
  }
  std::printf(
      "compared sphere %d capsule %d box %d rectangle %d pairs: max |d - d_FCL| %.2e m, "
      "unique points max %.2e m, normals max %.2e\n",
      compared[0], compared[1], compared[2], compared[3], max_dd, max_dp, max_de);
  for (int c : compared) EXPECT_GT(c, 200);
}

TEST(EnvironmentQuery, MatchesBruteForceWithACapacityOfItsOwn) {
  tc::RobotSetup r = tc::loadRobot(kJustin);
  r.collision.options.max_environment_pairs = 5;
  tc::CollisionData data(r.model, r.collision);
  tc::EnvironmentData env(r.collision);
  std::mt19937_64 gen(3);
  tc::ObstacleWorld world;
  int overflowed = 0;
  for (int trial = 0; trial < 30; ++trial) {
    tc::ObstacleSet a = makeSet("camera", 1.0), b = makeSet("scripted", 1.0);
    a.n = 12;
    b.n = 7;
    for (int i = 0; i < a.n; ++i) a.obstacles[i] = randomObstacle(gen, i, kShapes[i % 4]);
    for (int i = 0; i < b.n; ++i)
      b.obstacles[i] = randomObstacle(gen, 100 + i, kShapes[(i + 1) % 4]);
    ASSERT_EQ(world.update(a, 0), tc::ObstacleWorld::Update::Taken);
    ASSERT_EQ(world.update(b, 0), tc::ObstacleWorld::Update::Taken);
    ASSERT_EQ(world.size(), 19);
    const tc::DistanceReport self =
        tc::computeDistances(r.model, r.collision, data, randomQ(r.model, gen));
    const tc::EnvironmentReport& rep =
        tc::computeEnvironmentDistances(r.collision, data, world, env);
    // Brute force: every environment volume against every obstacle.
    std::vector<std::pair<double, int>> all;
    for (int oi = 0; oi < world.size(); ++oi)
      for (int v : r.collision.environment_volumes) {
        const auto uv = static_cast<std::size_t>(v);
        const double d = tc::obstacleDistance(r.collision.volumes[uv], data.placed[uv],
                                              r.collision.fcl[uv], world.placed(oi))
                             .distance;
        if (d <= rep.reporting_distance) all.emplace_back(d, oi * 1000 + v);
      }
    std::sort(all.begin(), all.end());
    ASSERT_EQ(rep.in_range, static_cast<int>(all.size()));
    ASSERT_EQ(rep.num_pairs, std::min<int>(5, all.size()));
    ASSERT_EQ(rep.overflow, rep.in_range - rep.num_pairs);
    overflowed += rep.overflow > 0;
    for (int i = 0; i < rep.num_pairs; ++i) {
      const tauguard::ContactPair& p = rep.pairs[i];
      EXPECT_EQ(p.distance, all[i].first);
      EXPECT_EQ(rep.obstacle[i] * 1000 + p.volume_a, all[i].second);
      EXPECT_EQ(p.cls, tauguard::PairClass::Environment);
      EXPECT_EQ(p.link_b, -1);
      EXPECT_EQ(p.body_b, -1);
      const tc::PlacedObstacle& o = world.placed(rep.obstacle[i]);
      EXPECT_EQ(p.obstacle_id, o.obstacle.id);
      EXPECT_EQ(p.source_id, tc::sourceId(world.sourceSet(o.source)->source.data()));
      EXPECT_LT((p.velocity_b - o.obstacle.velocityAt(p.point_b)).norm(), 1e-12);
    }
    EXPECT_EQ(rep.cutoff_distance,
              rep.overflow > 0 ? all[rep.num_pairs].first : rep.reporting_distance);
    // The self report is that of the robot alone: obstacles take none of its slots.
    tc::CollisionData alone(r.model, r.collision);
    alone.kin = data.kin;
    const tc::DistanceReport& ref = tc::computeDistancesFromKinematics(r.model, r.collision, alone);
    ASSERT_EQ(ref.num_pairs, self.num_pairs);
    for (int i = 0; i < ref.num_pairs; ++i)
      EXPECT_EQ(ref.pairs[i].distance, self.pairs[i].distance);
  }
  EXPECT_GT(overflowed, 3);  // the capacity was exercised
}

TEST(EnvironmentQuery, OptedOutLinksAreNeverPairedWithObstacles) {
  // The YAML key, read strictly: environment.exclude_links.
  const std::string tmp = (std::filesystem::temp_directory_path() /
                           ("tauguard_env_optout_" + std::to_string(::getpid()) + ".yaml"))
                              .string();
  {
    std::ifstream in(kJustin);
    std::ofstream out(tmp);
    out << in.rdbuf() << "\nenvironment:\n  exclude_links: [right_arm_link_7, right_hand]\n";
  }
  tc::RobotSetup r = tc::loadRobot(kJustin);
  const tc::CollisionModel cm = tc::loadCollisionYaml(r.model, tmp);
  {
    std::ofstream out(tmp);
    std::ifstream in(kJustin);
    out << in.rdbuf() << "\nenvironment:\n  exclude_links: [right_hand_typo]\n";
  }
  try {
    tc::loadCollisionYaml(r.model, tmp);
    ADD_FAILURE() << "an unknown link was accepted";
  } catch (const tauguard::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("right_hand_typo"), std::string::npos) << e.what();
    EXPECT_NE(e.field().find("exclude_links"), std::string::npos) << e.field();
    EXPECT_GT(e.line(), 0);
  }
  std::remove(tmp.c_str());
  const int l7 = r.model.linkIndex("right_arm_link_7"), hand = r.model.linkIndex("right_hand");
  ASSERT_GE(l7, 0);
  ASSERT_GE(hand, 0);
  EXPECT_EQ(cm.environment_excluded_links.size(), 2u);
  EXPECT_LT(cm.environment_volumes.size(), r.collision.environment_volumes.size());
  // A sphere enclosing the right hand: without the opt-out it is paired, with it not.
  tc::CollisionData full(r.model, r.collision), opt(r.model, cm);
  tc::EnvironmentData env_full(r.collision), env_opt(cm);
  const tgm::VectorX q = tgm::VectorX::Zero(r.model.nv);
  tc::computeDistances(r.model, r.collision, full, q);
  tc::computeDistances(r.model, cm, opt, q);
  tc::ObstacleSet set = makeSet("probe", 1.0);
  set.n = 1;
  set.obstacles[0].radius = 0.05;
  set.obstacles[0].oMo.p = tgm::linkPlacement(r.model, full.kin, hand).p;
  tc::ObstacleWorld world;
  world.update(set, 0);
  auto links = [&](const tc::EnvironmentReport& rep) {
    std::vector<int> ls;
    for (int i = 0; i < rep.num_pairs; ++i) ls.push_back(rep.pairs[i].link_a);
    return ls;
  };
  const std::vector<int> with =
      links(tc::computeEnvironmentDistances(r.collision, full, world, env_full));
  const std::vector<int> without = links(tc::computeEnvironmentDistances(cm, opt, world, env_opt));
  EXPECT_NE(std::find(with.begin(), with.end(), hand), with.end());
  EXPECT_EQ(std::find(without.begin(), without.end(), hand), without.end());
  EXPECT_EQ(std::find(without.begin(), without.end(), l7), without.end());
}

TEST(EnvironmentQuery, DistanceGradientMatchesFiniteDifferences) {
  // d(q) of a reported robot-obstacle pair: the gradient is -e^T J_x,a (the obstacle moves no
  // joint), compared with central differences of the re-evaluated pair.
  const tc::RobotSetup r = tc::loadRobot(kJustin);
  tc::CollisionData data(r.model, r.collision);
  tc::EnvironmentData env(r.collision);
  std::mt19937_64 gen(21);
  int checked = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 60 && checked < 80; ++trial) {
    const tgm::VectorX q = randomQ(r.model, gen);
    tc::computeDistances(r.model, r.collision, data, q);
    tc::ObstacleSet set = makeSet("fd", 1.0);
    set.n = 4;
    for (int i = 0; i < 4; ++i) set.obstacles[i] = randomObstacle(gen, i, kShapes[i]);
    tc::ObstacleWorld world;
    world.update(set, 0);
    const tc::EnvironmentReport& rep =
        tc::computeEnvironmentDistances(r.collision, data, world, env);
    for (int i = 0; i < rep.num_pairs; ++i) {
      const tauguard::ContactPair p = rep.pairs[i];
      if (p.distance < 5e-3) continue;
      const tc::PlacedObstacle& o = world.placed(rep.obstacle[i]);
      if (o.obstacle.shape == tc::ObstacleShape::Box) continue;  // FCL's GJK tolerance
      Eigen::Matrix3Xd J(3, r.model.nv);
      tgm::pointJacobianWorld(r.model, data.kin, p.body_a, p.point_a, J);
      const Eigen::RowVectorXd grad = -p.normal.transpose() * J;
      const double h = 1e-6;
      Eigen::RowVectorXd fd(r.model.nv);
      for (int k = 0; k < r.model.nv; ++k) {
        double d[2];
        for (int s = 0; s < 2; ++s) {
          tgm::VectorX qs = q;
          qs[k] += s == 0 ? h : -h;
          tgm::Data kin(r.model);
          tgm::forwardKinematics(r.model, kin, qs);
          tauguard::ContactPair ps = p;
          ASSERT_TRUE(tc::evaluateEnvironmentPair(r.collision, kin, o, p.source_id, ps));
          d[s] = ps.distance;
        }
        fd[k] = (d[0] - d[1]) / (2 * h);
      }
      const double err = (fd - grad).norm() / std::max(1.0, grad.norm());
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-5) << "pair " << i << " shape " << static_cast<int>(o.obstacle.shape);
      ++checked;
    }
  }
  std::printf("%d robot-obstacle pairs: worst relative gradient error %.2e\n", checked, worst);
  EXPECT_GT(checked, 40);
}

TEST(ObstacleWorld, ExpiredSetsAreDroppedAndReportedRefusedSetsKeepThePrevious) {
  tc::ObstacleWorld world;
  tc::ObstacleSet a = makeSet("camera", 0.1), b = makeSet("scripted", 0.5);
  a.n = 2;
  a.obstacles[0].radius = a.obstacles[1].radius = 0.1;
  a.obstacles[1].id = 1;
  b.n = 1;
  b.obstacles[0].radius = 0.2;
  EXPECT_EQ(world.update(a, 0), tc::ObstacleWorld::Update::Taken);
  EXPECT_EQ(world.update(b, 0), tc::ObstacleWorld::Update::Taken);
  EXPECT_EQ(world.size(), 3);
  EXPECT_EQ(world.sources(), 2);
  EXPECT_EQ(world.expire(100'000'000), 0);  // exactly its lifetime: still live
  EXPECT_EQ(world.expire(100'000'001), 1);
  EXPECT_EQ(world.expired(), 1u);
  EXPECT_STREQ(world.lastExpired(), "camera");
  EXPECT_EQ(world.size(), 1);
  EXPECT_EQ(world.placed(0).obstacle.radius, 0.2);
  // A newer set of a source replaces its older one and restarts its lifetime.
  b.obstacles[0].radius = 0.3;
  EXPECT_EQ(world.update(b, 400'000'000), tc::ObstacleWorld::Update::Taken);
  EXPECT_EQ(world.expire(800'000'000), 0);
  EXPECT_EQ(world.placed(0).obstacle.radius, 0.3);
  // Refused sets leave the previous one in place, with the fault.
  tc::ObstacleSet bad = b;
  bad.obstacles[0].oMo.p.x() = std::nan("");
  EXPECT_EQ(world.update(bad, 500'000'000), tc::ObstacleWorld::Update::Refused);
  EXPECT_EQ(world.lastFault(), tc::ObstacleFault::kNotFinite);
  bad = b;
  bad.n = 2;
  bad.obstacles[1] = bad.obstacles[0];
  EXPECT_EQ(world.update(bad, 500'000'000), tc::ObstacleWorld::Update::Refused);
  EXPECT_EQ(world.lastFault(), tc::ObstacleFault::kDuplicateId);
  bad = b;
  bad.lifetime_s = 0.0;
  EXPECT_EQ(world.update(bad, 500'000'000), tc::ObstacleWorld::Update::Refused);
  EXPECT_EQ(world.lastFault(), tc::ObstacleFault::kLifetime);
  bad = b;
  bad.obstacles[0].shape = tc::ObstacleShape::Box;  // no extents
  EXPECT_EQ(world.update(bad, 500'000'000), tc::ObstacleWorld::Update::Refused);
  EXPECT_EQ(world.lastFault(), tc::ObstacleFault::kSize);
  EXPECT_EQ(world.refused(), 4u);
  EXPECT_EQ(world.size(), 1);
  EXPECT_EQ(world.placed(0).obstacle.radius, 0.3);
  EXPECT_EQ(world.expire(900'000'001), 1);
  EXPECT_STREQ(world.lastExpired(), "scripted");
  EXPECT_EQ(world.size(), 0);
  // Sources beyond the capacity are counted, never placed over another's slot.
  for (int s = 0; s < tc::kMaxObstacleSources; ++s) {
    tc::ObstacleSet x = makeSet(("s" + std::to_string(s)).c_str(), 1.0);
    EXPECT_EQ(world.update(x, 0), tc::ObstacleWorld::Update::Taken);
  }
  EXPECT_EQ(world.update(makeSet("one-too-many", 1.0), 0), tc::ObstacleWorld::Update::NoSlot);
  EXPECT_EQ(world.noSlot(), 1u);
}

TEST(EnvironmentQuery, NoHeapAllocation) {
  const tc::RobotSetup r = tc::loadRobot(kJustin);
  tc::CollisionData data(r.model, r.collision);
  tc::EnvironmentData env(r.collision);
  tc::ObstacleWorld world;
  std::mt19937_64 gen(5);
  tc::ObstacleSet set = makeSet("scripted", 1.0);
  set.n = tc::kMaxObstacles;
  for (int i = 0; i < set.n; ++i)  // closed-form shapes (a box goes through FCL)
    set.obstacles[i] = randomObstacle(
        gen, i,
        i % 3 == 0 ? tc::ObstacleShape::Sphere
                   : (i % 3 == 1 ? tc::ObstacleShape::Capsule : tc::ObstacleShape::SweptRectangle));
  const tgm::VectorX q = randomQ(r.model, gen);
  tc::computeDistances(r.model, r.collision, data, q);  // warm-up
  tauguard::test::AllocationCounter::start();
  world.update(set, 0);
  world.expire(1);
  tc::computeDistances(r.model, r.collision, data, q);
  const tc::EnvironmentReport& rep = tc::computeEnvironmentDistances(r.collision, data, world, env);
  const long allocations = tauguard::test::AllocationCounter::stop();
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(rep.in_range, 0);
  // The counter sees allocations (it can fail).
  tauguard::test::AllocationCounter::start();
  tc::ObstacleWorld another;
  EXPECT_GT(tauguard::test::AllocationCounter::stop(), 0);
}

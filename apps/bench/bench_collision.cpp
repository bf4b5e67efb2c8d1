// Collision query benchmarks (Google Benchmark; registered here, run by `tauguard bench` or the
// standalone `bench_collision`). All in one run on the same volumes and configurations:
//  - CollisionQuery/<robot>/<set>: the full query (FK + bounding test + exact distances + n_p);
//  - NaiveFcl/<robot>/<set>: FK + fcl::distance with nearest points on every checked pair;
//  - CollisionQueryScale/<pairs>: the query on the first N pairs of the 51-DOF robot.
// Sets: `random` (uniform within joint limits) and `near` (hands close: the home posture of
// config/robots/README.md perturbed, kept when a left-side and a right-side volume are closer
// than 5 cm; for robots without that posture, random configurations with a pair closer than 3 cm).
// Same answers: at set-up every checked pair of every configuration is compared with FCL
// (fclVolumeDistance: fcl::distance, nearest points, signed; two swept triangles: FCL's exact
// triangle-triangle distance on the cores, its GJK being wrong on flat polytopes); counter
// `fcl_max_diff` is the largest
// |d_ours - d_fcl| over the `fcl_compared` separated pairs (penetrating pairs are not compared:
// FCL 0.7's EPA asserts on some of them).
#include <benchmark/benchmark.h>

#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>
#include <fcl/narrowphase/distance.h>

#include "apps/bench/left_out.hpp"

#include <filesystem>
#include <algorithm>
#include <limits>
#include <map>
#include <memory>
#include <random>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>

#include <Eigen/Geometry>
#include <cstring>

#include "collision_server/distance_query.hpp"
#include "collision_server/environment_query.hpp"

namespace tc = tauguard::collision;
namespace tgm = tauguard::model;
namespace fs = std::filesystem;

namespace {

struct Fixture {
  tc::RobotSetup robot;
  std::vector<tgm::VectorX> random_q, near_q;
  double fcl_max_diff = 0.0;
  long compared = 0, penetrating = 0;
  bool ok = false;
};

/// Home posture (config/robots/README.md): both hands in front of the chest, palms facing.
bool homePosture(const tgm::Model& m, tgm::VectorX& q) {
  const double arm[7] = {-0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25};
  const double mirror[7] = {-1, 1, -1, 1, -1, 1, -1};
  q = tgm::VectorX::Zero(m.nv);
  int found = 0;
  for (int k = 0; k < m.nv; ++k) {
    const std::string& n = m.joints[static_cast<std::size_t>(k)].name;
    for (int j = 0; j < 7; ++j) {
      if (n == "left_arm_joint_" + std::to_string(j + 1)) q[k] = arm[j], ++found;
      if (n == "right_arm_joint_" + std::to_string(j + 1)) q[k] = mirror[j] * arm[j], ++found;
    }
  }
  return found == 14;
}

bool startsWith(const std::string& s, const char* p) {
  return s.rfind(p, 0) == 0;
}

/// Closest distance between a volume on a left_* link and one on a right_* link (reported pairs).
double leftRightDistance(const tc::RobotSetup& r, const tc::DistanceReport& rep) {
  double d = 1e9;
  for (int i = 0; i < rep.num_pairs; ++i) {
    const std::string& a =
        r.model.links[static_cast<std::size_t>(rep.pairs[static_cast<std::size_t>(i)].link_a)].name;
    const std::string& b =
        r.model.links[static_cast<std::size_t>(rep.pairs[static_cast<std::size_t>(i)].link_b)].name;
    if ((startsWith(a, "left_") && startsWith(b, "right_")) ||
        (startsWith(a, "right_") && startsWith(b, "left_")))
      d = std::min(d, rep.pairs[static_cast<std::size_t>(i)].distance);
  }
  return d;
}

std::string robotFile(const std::string& name) {
  if (name == "panda")
    return std::string(TAUGUARD_SOURCE_DIR) + "/tests/services/collision/data/panda.collision.yaml";
  // `tauguard fit` models (config/robots/fitted) and, for naive FCL, the URDFs' own collision
  // meshes as convex hulls (docs/own-robot.md).
  if (name == "panda_fit" || name == "yumi_fit")
    return std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/fitted/" +
           name.substr(0, name.size() - 4) + ".collision.yaml";
  if (name == "panda_hulls") return std::string(TAUGUARD_SHARED_DIR) + "/robots/panda/panda.urdf";
  if (name == "yumi_hulls") return std::string(TAUGUARD_SHARED_DIR) + "/robots/yumi/yumi.urdf";
  return std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/" + name + ".collision.yaml";
}

tgm::VectorX randomQ(const tgm::Model& m, std::mt19937_64& gen) {
  tgm::VectorX q(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const tgm::JointInfo& j = m.joints[static_cast<std::size_t>(k)];
    const double lo = std::isfinite(j.lower) && j.upper > j.lower ? j.lower : -M_PI;
    const double hi = std::isfinite(j.upper) && j.upper > j.lower ? j.upper : M_PI;
    q[k] = std::uniform_real_distribution<double>(lo, hi)(gen);
  }
  return q;
}

/// Loaded once per robot; 256 random and up to 256 near-collision configurations.
Fixture& fixture(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;
  auto& f = cache[name];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  const std::string path = robotFile(name);
  if (!fs::exists(path)) return *f;
  try {
    f->robot = tc::loadRobot(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_collision: %s\n", e.what());
    return *f;  // e.g. the URDF is not there yet: the benchmark reports "not available"
  }
  tc::CollisionData data(f->robot.model, f->robot.collision);
  std::mt19937_64 gen(2012);
  tgm::VectorX home;
  const bool has_home = homePosture(f->robot.model, home);
  std::uniform_real_distribution<double> noise(-0.25, 0.25);
  for (int tries = 0; tries < 200000 && (f->random_q.size() < 256 || f->near_q.size() < 256);
       ++tries) {
    const tgm::VectorX q = randomQ(f->robot.model, gen);
    if (f->random_q.size() < 256) f->random_q.push_back(q);
    if (f->near_q.size() >= 256) continue;
    if (has_home) {
      tgm::VectorX qn = home;
      for (int k = 0; k < qn.size(); ++k) {
        const tgm::JointInfo& j = f->robot.model.joints[static_cast<std::size_t>(k)];
        qn[k] = std::clamp(qn[k] + noise(gen), j.lower, j.upper);
      }
      const tc::DistanceReport& rep =
          tc::computeDistances(f->robot.model, f->robot.collision, data, qn);
      const double d = leftRightDistance(f->robot, rep);
      if (d < 0.05 && d > -0.05) f->near_q.push_back(qn);
    } else {
      const tc::DistanceReport& rep =
          tc::computeDistances(f->robot.model, f->robot.collision, data, q);
      if (rep.num_pairs > 0 && rep.pairs[0].distance < 0.03 && rep.pairs[0].distance > -0.05)
        f->near_q.push_back(q);
    }
  }
  // Same answers as FCL on every checked pair of every configuration.
  const tc::CollisionModel& cm = f->robot.collision;
  for (const auto* set : {&f->random_q, &f->near_q}) {
    for (const tgm::VectorX& q : *set) {
      tc::computeDistances(f->robot.model, cm, data, q);
      for (const tc::VolumePair& p : cm.pairs) {
        const auto a = static_cast<std::size_t>(p.a), b = static_cast<std::size_t>(p.b);
        if (!tc::isSsv(cm.volumes[a].type) || !tc::isSsv(cm.volumes[b].type)) continue;
        const double ours = tc::pairDistance(cm, data, p).distance;
        if (ours < 1e-4) {  // FCL 0.7's EPA (penetration) asserts on some SSV pairs: not compared
          ++f->penetrating;
          continue;
        }
        const tc::SsvCore& ca = data.placed[a].core;
        const tc::SsvCore& cb = data.placed[b].core;
        double ref;
        if (ca.n >= 3 && cb.n >= 3) {
          // Swept triangles and lozenges: FCL's exact triangle-triangle distance (PQP) on the
          // cores (a rectangle as its two halves, the closest pair of them). Its GJK on the
          // cores as flat convex polytopes (fclVolumeDistance) is off by up to 5 cm on the
          // fitted models' finger lozenges, where dense sampling agrees with ours.
          Eigen::Vector3d t1[2][3], t2[2][3], pa, pb;
          const int n1 = tc::coreTriangles(ca, t1), n2 = tc::coreTriangles(cb, t2);
          double core = std::numeric_limits<double>::infinity();
          for (int i = 0; i < n1; ++i)
            for (int j = 0; j < n2; ++j)
              core = std::min(
                  core, fcl::detail::TriangleDistance<double>::triDistance(t1[i], t2[j], pa, pb));
          ref = core - cm.volumes[a].radius - cm.volumes[b].radius;
        } else {
          ref =
              tc::fclVolumeDistance(data.placed[a], cm.fcl[a], data.placed[b], cm.fcl[b]).distance;
        }
        f->fcl_max_diff = std::max(f->fcl_max_diff, std::abs(ours - ref));
        ++f->compared;
      }
    }
  }
  f->ok = !f->random_q.empty();
  if (f->near_q.empty()) f->near_q = f->random_q;
  return *f;
}

void runQuery(benchmark::State& state, const std::string& robot, bool near,
              int max_pair_count = -1) {
  Fixture& f = fixture(robot);
  if (!f.ok) {
    state.SkipWithError(("robot '" + robot + "' not available").c_str());
    return;
  }
  tc::CollisionModel cm = f.robot.collision;
  if (max_pair_count > 0 && static_cast<std::size_t>(max_pair_count) < cm.pairs.size())
    cm.pairs.resize(static_cast<std::size_t>(max_pair_count));
  tc::CollisionData data(f.robot.model, cm);
  const auto& qs = near ? f.near_q : f.random_q;
  std::size_t i = 0;
  long reported = 0, exact = 0;
  for (auto _ : state) {
    const tc::DistanceReport& rep = tc::computeDistances(f.robot.model, cm, data, qs[i]);
    benchmark::DoNotOptimize(rep.pairs[0].distance);
    reported += rep.num_pairs;
    exact += rep.exact_checked;
    if (++i == qs.size()) i = 0;
  }
  state.counters["pairs"] = static_cast<double>(cm.pairs.size());
  state.counters["volumes"] = static_cast<double>(cm.volumes.size());
  state.counters["reported"] =
      benchmark::Counter(static_cast<double>(reported), benchmark::Counter::kAvgIterations);
  state.counters["exact"] =
      benchmark::Counter(static_cast<double>(exact), benchmark::Counter::kAvgIterations);
  state.counters["near_set"] = static_cast<double>(f.near_q.size());
  state.counters["fcl_max_diff"] = f.fcl_max_diff;
  state.counters["fcl_compared"] = static_cast<double>(f.compared);
}

/// Naive FCL: FK, place volumes, fcl::distance (enable_nearest_points) on every checked pair.
void runNaiveFcl(benchmark::State& state, const std::string& robot, bool near,
                 int max_pair_count = -1) {
  Fixture& f = fixture(robot);
  if (!f.ok) {
    state.SkipWithError(("robot '" + robot + "' not available").c_str());
    return;
  }
  const tc::CollisionModel& cm = f.robot.collision;
  const std::size_t npairs =
      max_pair_count > 0
          ? std::min<std::size_t>(static_cast<std::size_t>(max_pair_count), cm.pairs.size())
          : cm.pairs.size();
  tc::CollisionData data(f.robot.model, cm);
  const auto& qs = near ? f.near_q : f.random_q;
  std::vector<fcl::Transform3d> T(cm.volumes.size());
  fcl::DistanceRequestd request(true);
  fcl::DistanceResultd result;
  std::size_t i = 0;
  for (auto _ : state) {
    tgm::forwardKinematics(f.robot.model, data.kin, qs[i]);
    for (std::size_t v = 0; v < cm.volumes.size(); ++v) {
      const int body = cm.volume_body[v];
      const tc::SE3 oMv = body < 0
                              ? cm.X_body_volume[v]
                              : data.kin.oMi[static_cast<std::size_t>(body)] * cm.X_body_volume[v];
      const tc::SE3 X = oMv * cm.fcl[v].X_volume_geometry;
      T[v].linear() = X.R;
      T[v].translation() = X.p;
    }
    double dmin = 1e9;
    for (std::size_t k = 0; k < npairs; ++k) {
      const tc::VolumePair& p = cm.pairs[k];
      result.clear();
      fcl::distance(cm.fcl[static_cast<std::size_t>(p.a)].geometry.get(),
                    T[static_cast<std::size_t>(p.a)],
                    cm.fcl[static_cast<std::size_t>(p.b)].geometry.get(),
                    T[static_cast<std::size_t>(p.b)], request, result);
      dmin = std::min(dmin, result.min_distance);
    }
    benchmark::DoNotOptimize(dmin);
    if (++i == qs.size()) i = 0;
  }
  state.counters["pairs"] = static_cast<double>(npairs);
}

void BM_CollisionQuery_Default_Random(benchmark::State& s) {
  runQuery(s, "justin19", false);
}
void BM_CollisionQuery_Default_Near(benchmark::State& s) {
  runQuery(s, "justin19", true);
}
void BM_NaiveFcl_Default_Random(benchmark::State& s) {
  runNaiveFcl(s, "justin19", false);
}
void BM_NaiveFcl_Default_Near(benchmark::State& s) {
  runNaiveFcl(s, "justin19", true);
}
void BM_CollisionQuery_Panda_Random(benchmark::State& s) {
  runQuery(s, "panda", false);
}
void BM_NaiveFcl_Panda_Random(benchmark::State& s) {
  runNaiveFcl(s, "panda", false);
}
void BM_CollisionQuery_Panda_Near(benchmark::State& s) {
  runQuery(s, "panda", true);
}
void BM_NaiveFcl_Panda_Near(benchmark::State& s) {
  runNaiveFcl(s, "panda", true);
}
void BM_CollisionQuery_Hands_Random(benchmark::State& s) {
  runQuery(s, "justin_hands", false);
}
void BM_CollisionQuery_Hands_Near(benchmark::State& s) {
  runQuery(s, "justin_hands", true);
}
void BM_NaiveFcl_Hands_Random(benchmark::State& s) {
  runNaiveFcl(s, "justin_hands", false);
}
void BM_CollisionQueryScale(benchmark::State& s) {
  runQuery(s, "justin_hands", false, static_cast<int>(s.range(0)));
}
void BM_NaiveFclScale(benchmark::State& s) {
  runNaiveFcl(s, "justin_hands", false, static_cast<int>(s.range(0)));
}

// ---- Environment (issue 14): the query on justin19 with N obstacles vs naive FCL ----------
// Obstacles: N random spheres, capsules and swept rectangles (closed-form shapes; a box goes
// through FCL in both) of 3-15 cm in the robot's reach (x -0.6..1.2, |y| <= 1.2, z 0.2..2 m),
// spread over ceil(N / 25) sources; the same 64 scenes for every row, one per configuration of
// the `random` set. EnvironmentQuery/justin19/N: the self query plus the robot-obstacle pairs
// (N = 0: the self query alone, the reference of the 1.5x goal at N = 10). NaiveFclEnv/N:
// FK + fcl::distance (nearest points) on every checked self pair and every environment volume
// x obstacle pair, on FCL shapes of the same volumes.
struct EnvScene {
  std::vector<tc::ObstacleSet> sets;
};

std::vector<EnvScene> envScenes(int n) {
  std::mt19937_64 gen(1400 + static_cast<unsigned>(n));
  std::uniform_real_distribution<double> x(-0.6, 1.2), y(-1.2, 1.2), z(0.2, 2.0), s(0.03, 0.15);
  std::vector<EnvScene> scenes(64);
  for (EnvScene& sc : scenes) {
    for (int i = 0; i < n; ++i) {
      if (i % 25 == 0) {
        sc.sets.emplace_back();
        const std::string name = "source" + std::to_string(i / 25);
        std::strncpy(sc.sets.back().source.data(), name.c_str(), tc::kSourceNameSize - 1);
        sc.sets.back().lifetime_s = 1.0;
      }
      tc::ObstacleSet& set = sc.sets.back();
      tc::Obstacle& o = set.obstacles[static_cast<std::size_t>(set.n++)];
      o.id = static_cast<std::uint32_t>(i);
      o.shape = i % 3 == 0
                    ? tc::ObstacleShape::Sphere
                    : (i % 3 == 1 ? tc::ObstacleShape::Capsule : tc::ObstacleShape::SweptRectangle);
      o.oMo.p = tc::Vec3(x(gen), y(gen), z(gen));
      o.oMo.R = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
      o.radius = 0.5 * s(gen);
      o.half_length = s(gen);
      o.half_extents = tc::Vec3(s(gen), s(gen), 0.0);
    }
  }
  return scenes;
}

// A second scene of 10 obstacles (the first row stays as it is): a work cell rather than
// obstacles spread through the whole reach. A table top (swept rectangle 0.8 x 1.2 m, 0.8 m
// high) and a wall behind the robot (2 x 2 m), six objects on the table (spheres and capsules
// of 3-8 cm), a person's hand (sphere, 6 cm) and forearm (capsule) in the right arm's
// workspace; 64 scenes, one per configuration of the `random` set.
std::vector<EnvScene> envWorkspaceScenes() {
  std::mt19937_64 gen(1410);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<EnvScene> scenes(64);
  for (EnvScene& sc : scenes) {
    sc.sets.emplace_back();
    tc::ObstacleSet& set = sc.sets.back();
    std::strncpy(set.source.data(), "workcell", tc::kSourceNameSize - 1);
    set.lifetime_s = 1.0;
    auto add = [&](tc::ObstacleShape shape) -> tc::Obstacle& {
      tc::Obstacle& o = set.obstacles[static_cast<std::size_t>(set.n)];
      o.id = static_cast<std::uint32_t>(set.n++);
      o.shape = shape;
      return o;
    };
    tc::Obstacle& table = add(tc::ObstacleShape::SweptRectangle);
    table.oMo.p = tc::Vec3(0.8, 0.0, 0.8);
    table.radius = 0.02;
    table.half_extents = tc::Vec3(0.4, 0.6, 0.0);
    tc::Obstacle& wall = add(tc::ObstacleShape::SweptRectangle);
    wall.oMo.p = tc::Vec3(-0.6, 0.0, 1.0);
    wall.oMo.R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    wall.radius = 0.02;
    wall.half_extents = tc::Vec3(1.0, 1.0, 0.0);
    for (int i = 0; i < 6; ++i) {
      tc::Obstacle& o = add(i % 2 ? tc::ObstacleShape::Capsule : tc::ObstacleShape::Sphere);
      o.radius = 0.03 + 0.05 * u(gen);
      o.half_length = 0.05 + 0.05 * u(gen);
      o.oMo.p = tc::Vec3(0.5 + 0.5 * u(gen), -0.5 + u(gen), 0.82 + o.radius);
      o.oMo.R = Eigen::AngleAxisd(M_PI / 2 * u(gen), Eigen::Vector3d::UnitX()).toRotationMatrix();
    }
    tc::Obstacle& hand = add(tc::ObstacleShape::Sphere);
    hand.radius = 0.06;
    hand.oMo.p = tc::Vec3(0.4 + 0.5 * u(gen), -0.6 + 0.6 * u(gen), 1.0 + 0.4 * u(gen));
    tc::Obstacle& forearm = add(tc::ObstacleShape::Capsule);
    forearm.radius = 0.045;
    forearm.half_length = 0.13;
    forearm.oMo.p = hand.oMo.p + tc::Vec3(0.0, -0.2, 0.0);
    forearm.oMo.R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }
  return scenes;
}

void runEnvironmentQueryOn(benchmark::State& state, const std::vector<EnvScene>& scenes, int n) {
  Fixture& f = fixture("justin19");
  std::vector<tc::ObstacleWorld> worlds(scenes.size());
  for (std::size_t k = 0; k < scenes.size(); ++k)
    for (const tc::ObstacleSet& set : scenes[k].sets) worlds[k].update(set, 0);
  const tc::CollisionModel& cm = f.robot.collision;
  tc::CollisionData data(f.robot.model, cm);
  tc::EnvironmentData env(cm);
  std::size_t i = 0;
  long env_pairs = 0, exact = 0;
  for (auto _ : state) {
    const tc::DistanceReport& rep =
        tc::computeDistances(f.robot.model, cm, data, f.random_q[i % f.random_q.size()]);
    benchmark::DoNotOptimize(rep.pairs[0].distance);
    if (n > 0) {
      const tc::EnvironmentReport& e =
          tc::computeEnvironmentDistances(cm, data, worlds[i % worlds.size()], env);
      benchmark::DoNotOptimize(e.pairs[0].distance);
      env_pairs += e.in_range;
      exact += e.exact_checked;
    }
    ++i;
  }
  state.counters["obstacles"] = n;
  state.counters["env_in_range"] =
      benchmark::Counter(static_cast<double>(env_pairs), benchmark::Counter::kAvgIterations);
  state.counters["env_exact"] =
      benchmark::Counter(static_cast<double>(exact), benchmark::Counter::kAvgIterations);
  state.counters["env_candidates"] = static_cast<double>(cm.environment_volumes.size() * n);
}

void runEnvironmentQuery(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  runEnvironmentQueryOn(state, envScenes(n), n);
}

void runEnvironmentQueryWorkspace(benchmark::State& state) {
  runEnvironmentQueryOn(state, envWorkspaceScenes(), 10);
}

void runNaiveFclEnvironment(benchmark::State& state) {
  Fixture& f = fixture("justin19");
  const int n = static_cast<int>(state.range(0));
  const std::vector<EnvScene> scenes = envScenes(n);
  const tc::CollisionModel& cm = f.robot.collision;
  // FCL shapes of the obstacles (set-up): sphere, capsule, the rectangle as a flat convex
  // polytope whose distance is reduced by the radius.
  struct FclObstacle {
    std::shared_ptr<fcl::CollisionGeometryd> g;
    fcl::Transform3d T;
    double extra = 0.0;
  };
  std::vector<std::vector<FclObstacle>> obs(scenes.size());
  for (std::size_t k = 0; k < scenes.size(); ++k)
    for (const tc::ObstacleSet& set : scenes[k].sets)
      for (int j = 0; j < set.n; ++j) {
        const tc::Obstacle& o = set.obstacles[static_cast<std::size_t>(j)];
        FclObstacle fo;
        fo.T.linear() = o.oMo.R;
        fo.T.translation() = o.oMo.p;
        if (o.shape == tc::ObstacleShape::Sphere) {
          fo.g = std::make_shared<fcl::Sphered>(o.radius);
        } else if (o.shape == tc::ObstacleShape::Capsule) {
          fo.g = std::make_shared<fcl::Capsuled>(o.radius, 2.0 * o.half_length);
        } else {
          const double hx = o.half_extents.x(), hy = o.half_extents.y();
          fo.g = std::make_shared<fcl::Convexd>(
              std::make_shared<std::vector<fcl::Vector3d>>(std::vector<fcl::Vector3d>{
                  {-hx, -hy, 0.0}, {hx, -hy, 0.0}, {hx, hy, 0.0}, {-hx, hy, 0.0}}),
              2,
              std::make_shared<std::vector<int>>(std::vector<int>{4, 0, 1, 2, 3, 4, 0, 3, 2, 1}));
          fo.extra = o.radius;
        }
        fo.g->computeLocalAABB();
        obs[k].push_back(fo);
      }
  tc::CollisionData data(f.robot.model, cm);
  std::vector<fcl::Transform3d> T(cm.volumes.size());
  fcl::DistanceRequestd request(true);
  fcl::DistanceResultd result;
  std::size_t i = 0;
  for (auto _ : state) {
    tgm::forwardKinematics(f.robot.model, data.kin, f.random_q[i % f.random_q.size()]);
    for (std::size_t v = 0; v < cm.volumes.size(); ++v) {
      const int body = cm.volume_body[v];
      const tc::SE3 oMv = body < 0
                              ? cm.X_body_volume[v]
                              : data.kin.oMi[static_cast<std::size_t>(body)] * cm.X_body_volume[v];
      const tc::SE3 X = oMv * cm.fcl[v].X_volume_geometry;
      T[v].linear() = X.R;
      T[v].translation() = X.p;
    }
    double dmin = 1e9;
    for (const tc::VolumePair& p : cm.pairs) {
      result.clear();
      fcl::distance(cm.fcl[static_cast<std::size_t>(p.a)].geometry.get(),
                    T[static_cast<std::size_t>(p.a)],
                    cm.fcl[static_cast<std::size_t>(p.b)].geometry.get(),
                    T[static_cast<std::size_t>(p.b)], request, result);
      dmin = std::min(dmin, result.min_distance);
    }
    for (const FclObstacle& o : obs[i % obs.size()])
      for (int v : cm.environment_volumes) {
        result.clear();
        fcl::distance(cm.fcl[static_cast<std::size_t>(v)].geometry.get(),
                      T[static_cast<std::size_t>(v)], o.g.get(), o.T, request, result);
        dmin = std::min(
            dmin, result.min_distance - o.extra - cm.fcl[static_cast<std::size_t>(v)].extra_radius);
      }
    benchmark::DoNotOptimize(dmin);
    ++i;
  }
  state.counters["obstacles"] = n;
}

}  // namespace

BENCHMARK(runEnvironmentQuery)->Name("EnvironmentQuery/justin19")->Arg(0)->Arg(10)->Arg(100);
BENCHMARK(runEnvironmentQueryWorkspace)->Name("EnvironmentQuery/justin19/workcell10");
BENCHMARK(runNaiveFclEnvironment)->Name("NaiveFclEnv/justin19")->Arg(0)->Arg(10)->Arg(100);
BENCHMARK(BM_CollisionQuery_Default_Random)->Name("CollisionQuery/justin19/random");
BENCHMARK(BM_CollisionQuery_Default_Near)->Name("CollisionQuery/justin19/near");
BENCHMARK(BM_NaiveFcl_Default_Random)->Name("NaiveFcl/justin19/random");
BENCHMARK(BM_NaiveFcl_Default_Near)->Name("NaiveFcl/justin19/near");
// The Panda rows need the third-party Panda of ../shared/robots (TAUGUARD_SHARED_DIR): without
// it they are left out, with a line saying so (a clone of the project alone).
const bool kPandaRegistered = [] {
  const std::string urdf = std::string(TAUGUARD_SHARED_DIR) + "/robots/panda/panda_collision.urdf";
  if (!std::filesystem::exists(urdf)) {
    tauguard::bench::leftOut().push_back(
        "CollisionQuery/panda/* and NaiveFcl/panda/* left out: " + urdf +
        " not found (third-party robot of ../shared, TAUGUARD_SHARED_DIR)");
    return false;
  }
  benchmark::RegisterBenchmark("CollisionQuery/panda/random", BM_CollisionQuery_Panda_Random);
  benchmark::RegisterBenchmark("NaiveFcl/panda/random", BM_NaiveFcl_Panda_Random);
  benchmark::RegisterBenchmark("CollisionQuery/panda/near", BM_CollisionQuery_Panda_Near);
  benchmark::RegisterBenchmark("NaiveFcl/panda/near", BM_NaiveFcl_Panda_Near);
  return true;
}();
// Fitted Panda and YuMi vs naive FCL on their meshes' convex hulls (third-party robots of
// ../shared: left out with a line without them).
const bool kFittedRegistered = [] {
  const std::string shared = std::string(TAUGUARD_SHARED_DIR) + "/robots/";
  bool any = false;
  for (const char* robot : {"panda", "yumi"}) {
    const std::string urdf = shared + robot + "/" + robot + ".urdf";
    if (!std::filesystem::exists(urdf)) {
      tauguard::bench::leftOut().push_back(
          std::string("CollisionQuery/") + robot + "_fit/* and NaiveFcl/" + robot +
          "_hulls/* left out: " + urdf + " not found (third-party robot of ../shared)");
      continue;
    }
    const std::string fit = std::string(robot) + "_fit", hulls = std::string(robot) + "_hulls";
    benchmark::RegisterBenchmark(("CollisionQuery/" + fit + "/random").c_str(),
                                 [fit](benchmark::State& st) { runQuery(st, fit, false); });
    benchmark::RegisterBenchmark(("NaiveFcl/" + hulls + "/random").c_str(),
                                 [hulls](benchmark::State& st) { runNaiveFcl(st, hulls, false); });
    any = true;
  }
  return any;
}();
BENCHMARK(BM_CollisionQuery_Hands_Random)->Name("CollisionQuery/justin_hands/random");
BENCHMARK(BM_CollisionQuery_Hands_Near)->Name("CollisionQuery/justin_hands/near");
BENCHMARK(BM_NaiveFcl_Hands_Random)->Name("NaiveFcl/justin_hands/random");
BENCHMARK(BM_CollisionQueryScale)
    ->Name("CollisionQueryScale")
    ->Arg(100)
    ->Arg(300)
    ->Arg(600)
    ->Arg(1000)
    ->Arg(100000);
BENCHMARK(BM_NaiveFclScale)
    ->Name("NaiveFclScale")
    ->Arg(100)
    ->Arg(300)
    ->Arg(600)
    ->Arg(1000)
    ->Arg(100000);

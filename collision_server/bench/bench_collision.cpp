// Collision query benchmarks (Google Benchmark; registered here, run by `tauguard bench` or the
// standalone `bench_collision`). All in one run on the same volumes and configurations:
//  - CollisionQuery/<robot>/<set>: the full query (FK + bounding test + exact distances + n_p);
//  - NaiveFcl/<robot>/<set>: FK + fcl::distance with nearest points on every checked pair;
//  - CollisionQueryScale/<pairs>: the query on the first N pairs of the 51-DOF robot.
// Sets: `random` (uniform within joint limits) and `near` (configurations with a pair closer
// than 3 cm: hands close or arms touching the torso).
#include <benchmark/benchmark.h>

#include <fcl/narrowphase/distance.h>

#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include "collision_server/distance_query.hpp"

namespace tc = tauguard::collision;
namespace tgm = tauguard::model;
namespace fs = std::filesystem;

namespace {

struct Fixture {
  tc::RobotSetup robot;
  std::vector<tgm::VectorX> random_q, near_q;
  bool ok = false;
};

std::string robotFile(const std::string& name) {
  if (name == "panda") return std::string(TAUGUARD_SOURCE_DIR) + "/tests/collision_server/data/panda.collision.yaml";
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
  for (int tries = 0; tries < 200000 && (f->random_q.size() < 256 || f->near_q.size() < 256); ++tries) {
    const tgm::VectorX q = randomQ(f->robot.model, gen);
    if (f->random_q.size() < 256) f->random_q.push_back(q);
    const tc::DistanceReport& rep = tc::computeDistances(f->robot.model, f->robot.collision, data, q);
    if (f->near_q.size() < 256 && rep.num_pairs > 0 && rep.pairs[0].distance < 0.03 && rep.pairs[0].distance > -0.05)
      f->near_q.push_back(q);
  }
  f->ok = !f->random_q.empty();
  if (f->near_q.empty()) f->near_q = f->random_q;
  return *f;
}

void runQuery(benchmark::State& state, const std::string& robot, bool near, int max_pair_count = -1) {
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
  state.counters["reported"] = benchmark::Counter(static_cast<double>(reported), benchmark::Counter::kAvgIterations);
  state.counters["exact"] = benchmark::Counter(static_cast<double>(exact), benchmark::Counter::kAvgIterations);
}

/// Naive FCL: FK, place volumes, fcl::distance (enable_nearest_points) on every checked pair.
void runNaiveFcl(benchmark::State& state, const std::string& robot, bool near, int max_pair_count = -1) {
  Fixture& f = fixture(robot);
  if (!f.ok) {
    state.SkipWithError(("robot '" + robot + "' not available").c_str());
    return;
  }
  const tc::CollisionModel& cm = f.robot.collision;
  const std::size_t npairs = max_pair_count > 0 ? std::min<std::size_t>(static_cast<std::size_t>(max_pair_count), cm.pairs.size())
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
      const tc::SE3 oMv = body < 0 ? cm.X_body_volume[v] : data.kin.oMi[static_cast<std::size_t>(body)] * cm.X_body_volume[v];
      const tc::SE3 X = oMv * cm.fcl[v].X_volume_geometry;
      T[v].linear() = X.R;
      T[v].translation() = X.p;
    }
    double dmin = 1e9;
    for (std::size_t k = 0; k < npairs; ++k) {
      const tc::VolumePair& p = cm.pairs[k];
      result.clear();
      fcl::distance(cm.fcl[static_cast<std::size_t>(p.a)].geometry.get(), T[static_cast<std::size_t>(p.a)],
                    cm.fcl[static_cast<std::size_t>(p.b)].geometry.get(), T[static_cast<std::size_t>(p.b)], request,
                    result);
      dmin = std::min(dmin, result.min_distance);
    }
    benchmark::DoNotOptimize(dmin);
    if (++i == qs.size()) i = 0;
  }
  state.counters["pairs"] = static_cast<double>(npairs);
}

void BM_CollisionQuery_Default_Random(benchmark::State& s) { runQuery(s, "justin19", false); }
void BM_CollisionQuery_Default_Near(benchmark::State& s) { runQuery(s, "justin19", true); }
void BM_NaiveFcl_Default_Random(benchmark::State& s) { runNaiveFcl(s, "justin19", false); }
void BM_NaiveFcl_Default_Near(benchmark::State& s) { runNaiveFcl(s, "justin19", true); }
void BM_CollisionQuery_Panda_Random(benchmark::State& s) { runQuery(s, "panda", false); }
void BM_NaiveFcl_Panda_Random(benchmark::State& s) { runNaiveFcl(s, "panda", false); }
void BM_CollisionQuery_Panda_Near(benchmark::State& s) { runQuery(s, "panda", true); }
void BM_NaiveFcl_Panda_Near(benchmark::State& s) { runNaiveFcl(s, "panda", true); }
void BM_CollisionQuery_Hands_Random(benchmark::State& s) { runQuery(s, "justin_hands", false); }
void BM_CollisionQuery_Hands_Near(benchmark::State& s) { runQuery(s, "justin_hands", true); }
void BM_NaiveFcl_Hands_Random(benchmark::State& s) { runNaiveFcl(s, "justin_hands", false); }
void BM_CollisionQueryScale(benchmark::State& s) { runQuery(s, "justin_hands", false, static_cast<int>(s.range(0))); }
void BM_NaiveFclScale(benchmark::State& s) { runNaiveFcl(s, "justin_hands", false, static_cast<int>(s.range(0))); }

}  // namespace

BENCHMARK(BM_CollisionQuery_Default_Random)->Name("CollisionQuery/justin19/random");
BENCHMARK(BM_CollisionQuery_Default_Near)->Name("CollisionQuery/justin19/near");
BENCHMARK(BM_NaiveFcl_Default_Random)->Name("NaiveFcl/justin19/random");
BENCHMARK(BM_NaiveFcl_Default_Near)->Name("NaiveFcl/justin19/near");
BENCHMARK(BM_CollisionQuery_Panda_Random)->Name("CollisionQuery/panda/random");
BENCHMARK(BM_NaiveFcl_Panda_Random)->Name("NaiveFcl/panda/random");
BENCHMARK(BM_CollisionQuery_Panda_Near)->Name("CollisionQuery/panda/near");
BENCHMARK(BM_NaiveFcl_Panda_Near)->Name("NaiveFcl/panda/near");
BENCHMARK(BM_CollisionQuery_Hands_Random)->Name("CollisionQuery/justin_hands/random");
BENCHMARK(BM_CollisionQuery_Hands_Near)->Name("CollisionQuery/justin_hands/near");
BENCHMARK(BM_NaiveFcl_Hands_Random)->Name("NaiveFcl/justin_hands/random");
BENCHMARK(BM_CollisionQueryScale)->Name("CollisionQueryScale")->Arg(100)->Arg(300)->Arg(600)->Arg(1000)->Arg(100000);
BENCHMARK(BM_NaiveFclScale)->Name("NaiveFclScale")->Arg(100)->Arg(300)->Arg(600)->Arg(1000)->Arg(100000);

// Benchmarks of one controller step, law (45), given the contact pairs: model update,
// M^-1, reflected masses, damping, projectors, joint limits and impedance.
// Registered with BENCHMARK(...); linked into `tauguard bench` (no main) and bench_law.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "controller/torque_law.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"

namespace {

using namespace tauguard;

struct Fixture {
  model::Model model;
  controller::Config config;
  std::unique_ptr<controller::LawData> data;
  Eigen::VectorXd q, qd;
  std::vector<ContactPair> pairs;
  controller::Targets targets;
};

/// Builds 35 active pairs between link-fixed points of different, non-adjacent bodies,
/// all within the field (d < d0), at a random configuration.
std::unique_ptr<Fixture> makeFixture(const std::string& urdf, const std::string& tcp, int n_pairs) {
  if (!std::filesystem::exists(urdf)) return nullptr;
  auto f = std::make_unique<Fixture>();
  f->model = model::loadUrdfFile(urdf);
  f->config.max_pairs = 64;
  if (f->model.linkIndex(tcp) < 0) return nullptr;  // no silent stand-in for the TCP either
  f->config.cartesian.link = tcp;
  f->data = std::make_unique<controller::LawData>(f->model, f->config);
  const int n = f->model.nv;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  f->q.resize(n);
  f->qd.resize(n);
  for (int k = 0; k < n; ++k) {
    const auto& j = f->model.joints[static_cast<std::size_t>(k)];
    const double lo = j.continuous ? -1.0 : j.lower, hi = j.continuous ? 1.0 : j.upper;
    f->q[k] = 0.5 * (lo + hi) + 0.3 * (hi - lo) * u(rng);
    f->qd[k] = 0.3 * u(rng);
  }
  model::Data md(f->model);
  model::forwardKinematics(f->model, md, f->q);
  // Candidate bodies: those with mass; pair bodies far apart in the tree.
  std::vector<int> bodies;
  for (int k = 0; k < n; ++k) bodies.push_back(k);
  int made = 0;
  for (int attempt = 0; made < n_pairs && attempt < 100000; ++attempt) {
    const int a = bodies[static_cast<std::size_t>(rng() % bodies.size())];
    const int b = bodies[static_cast<std::size_t>(rng() % bodies.size())];
    if (a == b || f->model.isAncestor(a, b) || f->model.isAncestor(b, a)) continue;
    ContactPair p;
    p.body_a = a;
    p.body_b = b;
    p.point_a = md.oMi[static_cast<std::size_t>(a)].p;
    p.point_b = md.oMi[static_cast<std::size_t>(b)].p;
    Eigen::Vector3d dvec = p.point_b - p.point_a;
    if (dvec.norm() < 1e-6) dvec = Eigen::Vector3d::UnitX();
    p.normal = dvec.normalized();
    p.distance = 0.01 + 0.08 * (0.5 + 0.5 * u(rng));  // inside d0 = 0.1: every pair active
    f->pairs.push_back(p);
    ++made;
  }
  f->targets.cartesian.p = Eigen::Vector3d(0.4, -0.2, 0.8);
  return f;
}

void runStep(benchmark::State& state, const std::string& urdf, const std::string& tcp) {
  auto f = makeFixture(urdf, tcp, 35);
  if (!f) {
    state.SkipWithError(("robot description or TCP link '" + tcp + "' not found: " + urdf).c_str());
    return;
  }
  for (auto _ : state) {
    const auto& tau =
        controller::step(f->model, f->config, *f->data, f->q, f->qd, f->pairs, f->targets);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
  state.counters["dof"] = f->model.nv;
  state.counters["pairs"] = static_cast<double>(f->data->n_pairs);
}

const std::string kRobots = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/";

void BM_LawStep_Justin19_35pairs(benchmark::State& s) {
  runStep(s, kRobots + "justin19.urdf", "right_tcp");
}
void BM_LawStep_JustinHands_35pairs(benchmark::State& s) {
  runStep(s, kRobots + "justin_hands.urdf", "right_tcp");
}
}  // namespace

BENCHMARK(BM_LawStep_Justin19_35pairs)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LawStep_JustinHands_35pairs)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

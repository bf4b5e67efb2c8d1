// Benchmarks of one controller step, law (45), given the contact pairs: model update,
// M^-1, reflected masses, damping, projectors, joint limits and impedance. And the controller
// step as the process runs it (issue 12 §1): ControllerCore::compute with a report of 35 real
// volume pairs of the robot's collision model, every pair re-evaluated at q_k (forward
// kinematics + 35 closed-form distances), then the law with all 35 pairs in the field; with its
// parts timed alone (ControllerStepParts: where the time goes).
// Registered with BENCHMARK(...); linked into `tauguard bench` (no main) and bench_law.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "controller/controller_core.hpp"
#include "controller/reflected_mass.hpp"
#include "controller/torque_law.hpp"
#include "services/collision/collision_model.hpp"
#include "services/collision/pair_geometry.hpp"
#include "services/model/dynamics.hpp"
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

/// A report of the n closest checked volume pairs of the robot's collision model at a random
/// configuration (as the collision server would send, distances of state k-1), and the law's
/// field widened (d0, z1, z2) so that every one of them is in range: the law does the full work
/// for n pairs. The step runs at q_k = q_{k-1} + 1 ms of joint motion.
struct CoreFixture {
  collision::RobotSetup setup;
  controller::Config config;
  std::unique_ptr<controller::ControllerCore> core;
  std::vector<ContactPair> pairs;
  Eigen::VectorXd q, qd;
  double farthest = 0;
};

std::unique_ptr<CoreFixture> makeCoreFixture(const std::string& robot, int n_pairs) {
  auto f = std::make_unique<CoreFixture>();
  f->setup = collision::loadRobot(robot);
  const model::Model& m = f->setup.model;
  f->config.max_pairs = 64;
  f->config.cartesian.link = "right_tcp";
  if (m.linkIndex("right_tcp") < 0) return nullptr;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  f->q.resize(m.nv);
  f->qd.resize(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const auto& j = m.joints[static_cast<std::size_t>(k)];
    f->q[k] = 0.5 * (j.lower + j.upper) + 0.3 * (j.upper - j.lower) * u(rng);
    f->qd[k] = 0.3 * u(rng);
  }
  model::Data kin(m);
  model::forwardKinematics(m, kin, f->q);
  const collision::PairEvaluator eval(f->setup.collision);
  std::vector<ContactPair> all;
  for (const collision::VolumePair& vp : f->setup.collision.pairs) {
    ContactPair c;
    c.volume_a = vp.a;
    c.volume_b = vp.b;
    c.link_a = f->setup.collision.volumes[static_cast<std::size_t>(vp.a)].link;
    c.link_b = f->setup.collision.volumes[static_cast<std::size_t>(vp.b)].link;
    eval.evaluate(kin, c);
    all.push_back(c);
  }
  std::sort(all.begin(), all.end(),
            [](const ContactPair& a, const ContactPair& b) { return a.distance < b.distance; });
  all.resize(static_cast<std::size_t>(std::min<int>(n_pairs, static_cast<int>(all.size()))));
  f->pairs = all;
  f->farthest = all.back().distance;
  // Every pair in the field and in the transition: d0, z1, z2 beyond the farthest one.
  const double reach = f->farthest + 0.2;
  f->config.potential.d0 = reach;
  f->config.shaping.z1 = 0.5 * reach;
  f->config.shaping.z2 = reach;
  f->core = std::make_unique<controller::ControllerCore>(m, f->config, nullptr, 0.001, 2.0,
                                                         &f->setup.collision);
  f->q += 0.001 * f->qd;  // state k
  return f;
}

controller::ContactReport coreReport(const CoreFixture& f) {
  return {std::span<const ContactPair>(f.pairs), f.config.potential.d0 + 0.02,
          f.config.potential.d0 + 0.02, 0};
}

void runControllerStep(benchmark::State& state, const std::string& robot) {
  auto f = makeCoreFixture(robot, 35);
  if (!f) {
    state.SkipWithError(("robot or TCP link 'right_tcp' not found: " + robot).c_str());
    return;
  }
  const controller::ContactReport report = coreReport(*f);
  std::uint64_t seq = 1;
  for (auto _ : state) {
    const auto& tau = f->core->compute(seq++, f->q, f->qd, controller::Contacts::Aged, report);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
  if (f->core->contacts() != controller::Contacts::Aged || f->core->law().n_pairs != 35) {
    state.SkipWithError("the report was not used with 35 pairs");
    return;
  }
  state.counters["dof"] = f->setup.model.nv;
  state.counters["pairs"] = static_cast<double>(f->core->law().n_pairs);
}

/// The parts of the controller step, each alone (same fixture): 0 forward kinematics, 1 the
/// re-evaluation of 35 pairs (kinematics given), 2 the model update computeAll (FK, M by CRBA,
/// g, Coriolis), 3 M^-1 (model::inverseInertia, along the tree), 4 the law step with 35 pairs (includes 2 and 3).
void runControllerPart(benchmark::State& state, const std::string& robot) {
  auto f = makeCoreFixture(robot, 35);
  if (!f) {
    state.SkipWithError(("robot not found: " + robot).c_str());
    return;
  }
  const model::Model& m = f->setup.model;
  model::Data kin(m);
  const collision::PairEvaluator eval(f->setup.collision);
  std::vector<ContactPair> work = f->pairs;
  controller::LawData law(m, f->config);
  controller::Targets targets;
  targets.cartesian.p = Eigen::Vector3d(0.4, -0.2, 0.8);
  model::forwardKinematics(m, kin, f->q);
  model::computeAll(m, law.model_data, f->q, f->qd);
  const int part = static_cast<int>(state.range(0));
  static const char* kNames[] = {"forward_kinematics", "reevaluate_35_pairs", "model_update",
                                 "inverse_inertia", "law_step_35_pairs"};
  state.SetLabel(kNames[part]);
  for (auto _ : state) {
    switch (part) {
      case 0:
        model::forwardKinematics(m, kin, f->q);
        benchmark::DoNotOptimize(kin.oMi.data());
        break;
      case 1:
        for (ContactPair& c : work) eval.evaluate(kin, c);
        benchmark::DoNotOptimize(work.data());
        break;
      case 2:
        model::computeAll(m, law.model_data, f->q, f->qd);
        benchmark::DoNotOptimize(law.model_data.M.data());
        break;
      case 3:
        model::inverseInertia(m, law.model_data, law.Minv);
        benchmark::DoNotOptimize(law.Minv.data());
        break;
      default: {
        // The re-evaluated pairs (state k), as the core hands them to the law.
        for (ContactPair& c : work) eval.evaluate(kin, c);
        const auto& tau = controller::step(m, f->config, law, f->q, f->qd, work, targets);
        benchmark::DoNotOptimize(tau.data());
      }
    }
    benchmark::ClobberMemory();
  }
  state.counters["dof"] = m.nv;
}

const std::string kRobots = std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/";

void BM_LawStep_Justin19_35pairs(benchmark::State& s) {
  runStep(s, kRobots + "justin19.urdf", "right_tcp");
}
void BM_LawStep_JustinHands_35pairs(benchmark::State& s) {
  runStep(s, kRobots + "justin_hands.urdf", "right_tcp");
}
void BM_ControllerStep_Justin19_35pairs(benchmark::State& s) {
  runControllerStep(s, "justin19");
}
void BM_ControllerStep_JustinHands_35pairs(benchmark::State& s) {
  runControllerStep(s, "justin_hands");
}
void BM_ControllerStepParts_Justin19(benchmark::State& s) {
  runControllerPart(s, "justin19");
}
void BM_ControllerStepParts_JustinHands(benchmark::State& s) {
  runControllerPart(s, "justin_hands");
}
}  // namespace

BENCHMARK(BM_ControllerStep_Justin19_35pairs)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_ControllerStep_JustinHands_35pairs)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_ControllerStepParts_Justin19)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControllerStepParts_JustinHands)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LawStep_Justin19_35pairs)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_LawStep_JustinHands_35pairs)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

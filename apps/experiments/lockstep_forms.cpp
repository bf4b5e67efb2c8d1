#include "apps/experiments/lockstep_forms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "apps/pipeline/inproc_pipeline.hpp"

namespace tauguard::experiments {

namespace {

struct Accumulator {
  double max = 0.0, sum2 = 0.0;
  long n = 0;
  void add(double v) {
    max = std::max(max, v);
    sum2 += v * v;
    ++n;
  }
  Spread spread() const { return {max, n > 0 ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0, n}; }
};

/// A pipeline set up as runInproc does (brakes, initial velocity).
std::unique_ptr<pipeline::InprocPipeline> makePipeline(const RunSpec& spec, bool pipelined) {
  pipeline::InprocConfig ic;
  ic.robot = spec.robot;
  ic.scene = spec.scene;
  ic.controller_config = spec.controller;
  ic.bridge_config = spec.bridge_config;
  ic.pipelined = pipelined;
  auto p = std::make_unique<pipeline::InprocPipeline>(ic);
  const model::Model& m = p->model();
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(p->scene()->q0.data(), m.nv);
  Eigen::VectorXd dq0 = Eigen::VectorXd::Zero(m.nv);
  if (!spec.dq0.empty()) {
    if (static_cast<int>(spec.dq0.size()) != m.nv)
      throw std::runtime_error("dq0 has " + std::to_string(spec.dq0.size()) + " entries");
    dq0 = Eigen::Map<const Eigen::VectorXd>(spec.dq0.data(), m.nv);
  }
  if (!spec.locked_joints.empty()) {
    std::vector<int> idx;
    for (const auto& n : spec.locked_joints) {
      const int k = m.jointIndex(n);
      if (k < 0) throw std::runtime_error("locked joint '" + n + "' is not a joint of " + m.name);
      idx.push_back(k);
    }
    p->sim().lockJoints(idx, q0);
  }
  p->sim().setState(q0, dq0);
  return p;
}

double smallestDistance(const collision::DistanceReport& r) {
  return r.num_pairs > 0 ? r.pairs[0].distance : r.reporting_distance;
}

controller::ContactReport asReport(const collision::DistanceReport& r) {
  return {std::span<const ContactPair>(r.pairs.data(), static_cast<std::size_t>(r.num_pairs)),
          r.reporting_distance, r.cutoff_distance, r.overflow};
}

}  // namespace

LockstepFormsDifference compareLockstepForms(const RunSpec& spec) {
  auto same = makePipeline(spec, false);
  auto pipe = makePipeline(spec, true);
  const model::Model& m = same->model();
  const collision::CollisionModel& cm = same->collisionModel();
  // Shadows on the pipelined run's states: the same-state answer, and the answer without the
  // re-evaluation (the previous report's values as they were, no collision model).
  const controller::Config law = pipe->controller().config();
  const controller::Scene* scene = pipe->scene();
  controller::ControllerCore fresh(m, law, scene, pipe->period(), 2.0, &cm);
  controller::ControllerCore stale(m, law, scene, pipe->period(), 2.0, nullptr);
  collision::DistanceReport previous;
  bool have_previous = false;

  LockstepFormsDifference out;
  out.steps = std::lround(spec.duration / same->period());
  out.min_distance = std::numeric_limits<double>::infinity();
  Accumulator cl_d, cl_tau, ps_tau, st_tau, st_d;
  for (long k = 0; k < out.steps; ++k) {
    same->step();
    pipe->step();
    const auto seq = static_cast<std::uint64_t>(k);
    const double d_same = smallestDistance(same->report());
    out.min_distance = std::min(out.min_distance, d_same);
    cl_d.add(std::abs(d_same - smallestDistance(pipe->report())));
    cl_tau.add((same->commanded() - pipe->commanded()).cwiseAbs().maxCoeff());
    const Eigen::VectorXd& tau_fresh = fresh.compute(
        seq, pipe->q(), pipe->qd(), controller::Contacts::Fresh, asReport(pipe->report()));
    if (have_previous) {
      ps_tau.add((pipe->commanded() - tau_fresh).cwiseAbs().maxCoeff());
      const Eigen::VectorXd& tau_stale =
          stale.compute(seq, pipe->q(), pipe->qd(), controller::Contacts::Aged, asReport(previous));
      st_tau.add((tau_stale - tau_fresh).cwiseAbs().maxCoeff());
      // Aged distances against the same volume pairs at q_k (the re-evaluated ones).
      const auto now = pipe->controller().evaluatedPairs();
      for (int i = 0; i < previous.num_pairs && i < static_cast<int>(now.size()); ++i)
        st_d.add(std::abs(previous.pairs[static_cast<std::size_t>(i)].distance -
                          now[static_cast<std::size_t>(i)].distance));
    } else {
      stale.compute(seq, pipe->q(), pipe->qd(), controller::Contacts::None, {});
    }
    previous = pipe->report();
    have_previous = true;
  }
  out.closed_loop_distance = cl_d.spread();
  out.closed_loop_torque = cl_tau.spread();
  out.per_state_torque = ps_tau.spread();
  out.stale_torque = st_tau.spread();
  out.stale_distance = st_d.spread();
  return out;
}

}  // namespace tauguard::experiments

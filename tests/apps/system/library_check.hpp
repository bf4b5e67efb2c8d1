#pragma once
// The lockstep checks every multi-process pipeline test makes (on loopback, across network
// namespaces, with DDS Security): the processes' contact pairs and torques equal what the
// libraries compute in this process for the same recorded states, and the bridge answered
// every state. One copy, used by tests/services/{system,netns,security}.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "services/collision/collision_model.hpp"
#include "collision_server/distance_query.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "controller/scene.hpp"
#include "apps/launch/system_recorder.hpp"

namespace tauguard::test {

inline Eigen::VectorXd vec(const std::array<double, 64>& a, int n) {
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

/// Contact pairs and torques of the recorded states equal the libraries' to 1e-12. Best-effort
/// samples can be lost on the way to the test's recorder (not in the pipeline: the bridge's own
/// count of unanswered states is checked by expectEveryStateAnswered), so every state recorded
/// with its pairs and command is compared: at least 90 % of those from the first compared one
/// on, and \p min_fraction of all (below 0.9 where discovery may let the recorder start late).
/// \p label names the set-up in the printed line. \p pipelined: the controller ran
/// `--lockstep --pipelined` (state k answered with state k-1's report re-evaluated at q_k; the
/// first state with none); the reference then goes through the same intake rule. \p robot: the
/// collision server's `--robot` (collision::loadRobot's forms).
inline void expectPipelineMatchesLibraries(node::SystemRecorder& rec, int steps,
                                           const std::string& scene_path, const std::string& label,
                                           double min_fraction = 0.9, bool pipelined = false,
                                           double recorded_fraction = 0.9,
                                           const std::string& robot = "justin19") {
  const auto states = rec.states();
  const auto pairs = rec.pairs();
  const auto commands = rec.commands();
  const collision::RobotSetup setup = collision::loadRobot(robot);
  const model::Model& m = setup.model;
  collision::CollisionData cd(m, setup.collision);
  const controller::Scene scene = controller::loadScene(scene_path, m.nv);
  const controller::Config law = controller::loadConfigFile(scene.controller_config);
  controller::ControllerCore reference(m, law, &scene, 0.001, 2.0, &setup.collision);
  // The controller process's rule for which report serves which state (lockstep: each arrives).
  controller::ContactIntake intake(m, 5, controller::ContactIntake::kLockstepBudgetNs,
                                   pipelined ? 1 : 0);
  double worst_tau = 0, worst_d = 0;
  int active = 0, compared = 0, first_compared = -1;
  std::string missing;          // states recorded without their command (c) or pairs (p)
  bool previous_known = false;  // pipelined: the state before was recorded (its report is known)
  for (int k = 0; k < steps; ++k) {
    const auto s = states.find(static_cast<std::uint64_t>(k));
    Eigen::VectorXd q(m.nv), qd = Eigen::VectorXd::Zero(m.nv);
    if (s != states.end()) {
      q = vec(s->second.q(), m.nv);
      qd = vec(s->second.dq(), m.nv);
    } else if (k == 0) {
      q = Eigen::Map<const Eigen::VectorXd>(scene.q0.data(),
                                            m.nv);  // the bridge starts at rest at q0
    } else {
      previous_known = false;
      continue;
    }
    const bool report_known = !pipelined || k == 0 || previous_known;
    previous_known = true;
    const collision::DistanceReport& r = collision::computeDistances(m, setup.collision, cd, q);
    intake.beginState({1, static_cast<std::uint64_t>(k)});
    intake.offer(
        {1, static_cast<std::uint64_t>(k)}, static_cast<std::uint32_t>(r.num_pairs),
        std::span<const ContactPair>(r.pairs.data(), static_cast<std::size_t>(r.num_pairs)),
        r.reporting_distance, r.cutoff_distance, static_cast<std::uint32_t>(r.overflow));
    controller::ContactReport report;
    const controller::Contacts used = intake.select(report);
    const Eigen::VectorXd& tau =
        reference.compute(static_cast<std::uint64_t>(k), q, qd, used, report);
    for (int i = 0; i < reference.law().n_pairs; ++i)
      active += reference.law().pairs[static_cast<std::size_t>(i)].a_des > 0;
    const auto c = commands.find(static_cast<std::uint64_t>(k));
    const auto p = pairs.find(static_cast<std::uint64_t>(k));
    if (!report_known) continue;  // the report it used is of a state the recorder lost
    if (c == commands.end() || p == pairs.end()) {
      if (missing.size() < 600) {
        missing.append(" ").append(std::to_string(k));
        if (c == commands.end()) missing.push_back('c');
        if (p == pairs.end()) missing.push_back('p');
      }
      continue;
    }
    ASSERT_EQ(c->second.contacts(), static_cast<int>(used))
        << "lockstep command " << k << " did not use the report the form prescribes ("
        << (pipelined ? "state k-1's" : "its state's") << ")";
    ASSERT_EQ(static_cast<int>(p->second.n()), r.num_pairs) << "state " << k;
    for (int i = 0; i < r.num_pairs; ++i) {
      const auto& mp = p->second.pairs()[static_cast<std::size_t>(i)];
      const ContactPair& lp = r.pairs[static_cast<std::size_t>(i)];
      ASSERT_EQ(mp.link_a(), lp.link_a);
      ASSERT_EQ(mp.link_b(), lp.link_b);
      worst_d = std::max(worst_d, std::abs(mp.distance() - lp.distance));
      for (int a = 0; a < 3; ++a)
        worst_d = std::max({worst_d, std::abs(mp.point_a()[a] - lp.point_a[a]),
                            std::abs(mp.normal()[a] - lp.normal[a])});
    }
    worst_tau = std::max(worst_tau, (tau - vec(c->second.tau(), m.nv)).cwiseAbs().maxCoeff());
    if (first_compared < 0) first_compared = k;
    ++compared;
  }
  EXPECT_GE(compared, static_cast<int>((steps - std::max(first_compared, 0)) * recorded_fraction))
      << "too few states recorded with their pairs and command;"
      << " recorded without them:" << missing;
  EXPECT_GE(compared, static_cast<int>(steps * min_fraction))
      << "the recorder started recording late (first state compared: " << first_compared << ")";
  EXPECT_LE(worst_d, 1e-12);
  EXPECT_LE(worst_tau, 1e-12);
  EXPECT_GT(active, 0) << "the scene never activated a pair: the test would not exercise the law";
  std::printf(
      "%s vs libraries: %d of %d states compared (from state %d), worst pair difference %.2e, "
      "worst torque difference %.2e Nm\n",
      label.c_str(), compared, steps, first_compared, worst_d, worst_tau);
}

/// The bridge's last latency report: in lockstep, overruns counts the states it had to give up
/// on; every state answered, all cycles run.
inline void expectEveryStateAnswered(node::SystemRecorder& rec, int steps,
                                     std::chrono::seconds wait = std::chrono::seconds(20)) {
  ASSERT_TRUE(rec.waitForReport(
      "sim_bridge",
      [&](const msg::LatencyReport& r) { return r.cycles() >= static_cast<std::uint64_t>(steps); },
      wait))
      << "no final latency report from the bridge";
  const msg::LatencyReport r = rec.reports().at("sim_bridge");
  EXPECT_EQ(r.overruns(), 0u) << "the bridge gave up waiting for " << r.overruns() << " commands";
  EXPECT_EQ(r.cycles(), static_cast<std::uint64_t>(steps));
}

}  // namespace tauguard::test

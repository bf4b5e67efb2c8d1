// No heap allocation in the control step after set-up.
//
// Instrument: the project's shared allocation counter (tests/support/alloc_counter.hpp,
// target tauguard_test_alloc). It interposes the C allocator (malloc, calloc, realloc,
// aligned_alloc, posix_memalign, memalign), so every heap allocation of the calling thread is
// seen: Eigen's aligned_malloc (which EIGEN_RUNTIME_NO_MALLOC would only catch through
// eigen_assert, i.e. not in a Release build), libstdc++'s operator new (std::vector,
// std::string), yaml-cpp, the model library. It is armed around steady-state steps in every
// mode of the law.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "controller/torque_law.hpp"
#include "law_fixture.hpp"
#include "tests/support/alloc_counter.hpp"

using namespace tauguard;
using namespace tauguard::controller;

TEST(NoAllocation, CounterSeesEigenAndStdAllocations) {  // the instrument works
  using test::AllocationCounter;
  AllocationCounter::start();
  Eigen::VectorXd v(100);
  v.setZero();
  EXPECT_GE(AllocationCounter::stop(), 1);
  AllocationCounter::start();
  auto* w = new std::vector<double>(10);
  const long n_new = AllocationCounter::stop();
  delete w;
  EXPECT_GE(n_new, 2);
}

TEST(NoAllocation, ControlStepDoesNotAllocate) {
  const auto robot = test::loadTwoArmRobot();
  const auto& m = robot.model;
  model::Data md(m);
  Eigen::VectorXd q(m.nv), qd(m.nv), q_post(m.nv);
  for (int k = 0; k < m.nv; ++k) {
    const auto& j = m.joints[static_cast<std::size_t>(k)];
    q[k] = j.continuous ? 0.3 : j.lower + 0.03 + 0.37 * (j.upper - j.lower) * ((k % 3) / 2.0);
    qd[k] = 0.1 * ((k % 5) - 2);
  }
  q_post = q * 0.9;
  model::forwardKinematics(m, md, q);
  std::vector<ContactPair> pairs;
  for (int i = 0; i < 12; ++i) {
    const auto& [a, b] = robot.link_pairs[static_cast<std::size_t>(i) % robot.link_pairs.size()];
    test::SpherePair s{m.linkIndex(a), m.linkIndex(b), Eigen::Vector3d(0.01 * i, 0, 0),
                       Eigen::Vector3d::Zero(), 0.0};
    ContactPair p = test::makeContact(m, md, s);
    p.distance = -0.01 + 0.012 * i;  // penetration, locked, transition, free, out of range
    pairs.push_back(p);
  }
  Targets targets;
  targets.cartesian.p = Eigen::Vector3d(0.3, -0.2, 0.5);
  targets.q_posture = &q_post;
  for (auto form : {PairForm::TwoRow, PairForm::Relative})
    for (auto mode : {ProjectionMode::Shaped, ProjectionMode::Classical})
      for (auto prio : {PriorityOrder::Identity, PriorityOrder::Distance, PriorityOrder::Input,
                        PriorityOrder::Project})
        for (int cap : {64, 5}) {  // 5: overflow path
          Config c;
          c.cartesian.link = robot.tcp;
          c.posture.enabled = true;
          c.form = form;
          c.mode = mode;
          c.priority = prio;
          if (prio == PriorityOrder::Project)
            c.projected_links = {{"right_hand", "left_hand"}, {"head", "right_hand"}};
          c.max_pairs = cap;
          LawData data(m, c);
          step(m, c, data, q, qd, pairs, targets);  // warm-up
          test::AllocationCounter::start();
          for (int r = 0; r < 20; ++r) {
            q[0] += 1e-4;
            step(m, c, data, q, qd, pairs, targets);
          }
          const long allocations = test::AllocationCounter::stop();
          EXPECT_EQ(allocations, 0)
              << "form " << static_cast<int>(form) << " mode " << static_cast<int>(mode)
              << " priority " << static_cast<int>(prio) << " cap " << cap;
          EXPECT_TRUE(data.tau_cmd.allFinite());
          EXPECT_EQ(data.overflow, cap == 5);
        }
}

// The failure paths (torque_law.hpp, "Failures act") do not allocate either: a NaN in q (M not
// finite: safe torque) and a NaN target (impedance undefined: level b dropped), then back.
TEST(NoAllocation, FailurePathsDoNotAllocate) {
  const auto robot = test::loadTwoArmRobot();
  const auto& m = robot.model;
  Eigen::VectorXd q = Eigen::VectorXd::Constant(m.nv, 0.2),
                  qd = Eigen::VectorXd::Constant(m.nv, 0.1), q_bad = q;
  q_bad[1] = std::numeric_limits<double>::quiet_NaN();
  Config c;
  c.cartesian.link = robot.tcp;
  c.joint_limits.enabled = false;
  c.posture.enabled = true;
  LawData data(m, c);
  Targets good, bad;
  good.cartesian.p = Eigen::Vector3d(0.3, -0.2, 0.5);
  good.q_posture = &q;
  bad = good;
  bad.cartesian.p.x() = std::numeric_limits<double>::quiet_NaN();
  step(m, c, data, q, qd, {}, good);  // warm-up
  test::AllocationCounter::start();
  for (int r = 0; r < 10; ++r) {
    step(m, c, data, q_bad, qd, {}, good);
    step(m, c, data, q, qd, {}, bad);
    step(m, c, data, q, qd, {}, good);
  }
  EXPECT_EQ(test::AllocationCounter::stop(), 0);
  EXPECT_EQ(data.inertia_fault_cycles, 10U);
  EXPECT_EQ(data.impedance_fault_cycles, 10U);
  EXPECT_EQ(data.faults, kLawFaultNone);
}

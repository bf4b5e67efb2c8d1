// No heap allocation in the control step after set-up.
//
// Instrument: this executable interposes the C allocator (malloc, calloc, realloc,
// aligned_alloc, posix_memalign, memalign; glibc's documented "replacing malloc", forwarding
// to __libc_*). Every heap allocation in the process goes through it: Eigen's
// aligned_malloc (std::malloc, which EIGEN_RUNTIME_NO_MALLOC would only catch through
// eigen_assert, i.e. not in a Release build), libstdc++'s operator new (std::vector,
// std::string), yaml-cpp, the model library. The counter is armed around steady-state steps
// in every mode of the law.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <vector>

#include "controller/torque_law.hpp"
#include "law_fixture.hpp"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
inline void count() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  count();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t al, std::size_t n) {
  count();
  return __libc_memalign(al, n);
}
void* aligned_alloc(std::size_t al, std::size_t n) {
  count();
  return __libc_memalign(al, n);
}
int posix_memalign(void** out, std::size_t al, std::size_t n) {
  count();
  *out = __libc_memalign(al, n);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}

using namespace tauguard;
using namespace tauguard::controller;

TEST(NoAllocation, CounterSeesEigenAndStdAllocations) {  // the instrument works
  g_allocations = 0;
  g_armed = true;
  Eigen::VectorXd v(100);
  v.setZero();
  g_armed = false;
  EXPECT_GE(g_allocations.load(), 1);
  g_allocations = 0;
  g_armed = true;
  auto* w = new std::vector<double>(10);
  g_armed = false;
  delete w;
  EXPECT_GE(g_allocations.load(), 2);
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
    test::SpherePair s{m.linkIndex(a), m.linkIndex(b), Eigen::Vector3d(0.01 * i, 0, 0), Eigen::Vector3d::Zero(), 0.0};
    ContactPair p = test::makeContact(m, md, s);
    p.distance = -0.01 + 0.012 * i;  // penetration, locked, transition, free, out of range
    pairs.push_back(p);
  }
  Targets targets;
  targets.cartesian.p = Eigen::Vector3d(0.3, -0.2, 0.5);
  targets.q_posture = &q_post;
  for (auto form : {PairForm::TwoRow, PairForm::Relative})
    for (auto mode : {ProjectionMode::Shaped, ProjectionMode::Classical})
      for (auto prio : {PriorityOrder::Identity, PriorityOrder::Distance, PriorityOrder::Input})
        for (int cap : {64, 5}) {  // 5: overflow path
          Config c;
          c.cartesian.link = robot.tcp;
          c.posture.enabled = true;
          c.form = form;
          c.mode = mode;
          c.priority = prio;
          c.max_pairs = cap;
          LawData data(m, c);
          step(m, c, data, q, qd, pairs, targets);  // warm-up
          g_allocations = 0;
          g_armed = true;
          for (int r = 0; r < 20; ++r) {
            q[0] += 1e-4;
            step(m, c, data, q, qd, pairs, targets);
          }
          g_armed = false;
          EXPECT_EQ(g_allocations.load(), 0) << "form " << static_cast<int>(form) << " mode " << static_cast<int>(mode)
                                             << " priority " << static_cast<int>(prio) << " cap " << cap;
          EXPECT_TRUE(data.tau_cmd.allFinite());
          EXPECT_EQ(data.overflow, cap == 5);
        }
}

// The CPU plan of demo, soak and bench latency (`--loop-cpu N`, apps/launch/cpu_plan.hpp): the
// loop's critical path (bridge, controller, the ping-pongs' two ends) on CPU N, every other
// process on the other CPUs, and the refusals that name the option and the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "apps/launch/cpu_plan.hpp"
#include "services/node/cpu_affinity.hpp"

namespace {

using tauguard::launch::CpuPlan;
using tauguard::launch::ProcessSpec;
using tauguard::launch::RunPlan;

/// The value after --cpus in \p s, "" if none (and fails if it is there twice).
std::string cpusOf(const ProcessSpec& s) {
  EXPECT_LE(std::count(s.args.begin(), s.args.end(), "--cpus"), 1) << s.name;
  const auto it = std::find(s.args.begin(), s.args.end(), "--cpus");
  return it == s.args.end() || it + 1 == s.args.end() ? "" : *(it + 1);
}

TEST(CpuPlan, TheLoopOnItsCpuAndEveryOtherProcessOnTheRest) {
  const CpuPlan p = CpuPlan::split(2, {0, 1, 2, 3});
  EXPECT_EQ(p.loop_cpu, 2);
  EXPECT_EQ(p.others, (std::vector<int>{0, 1, 3}));
  RunPlan plan;
  for (const char* n : {"collision_server", "controller", "monitor", "viz", "record", "obstacles"})
    plan.services.push_back(tauguard::launch::service(n, {"--robot", "justin19"}));
  plan.driver = tauguard::launch::service("sim_bridge", {"--steps", "10"});
  p.place(plan);
  for (const ProcessSpec& s : plan.services) {
    const bool loop = s.name == "controller";
    EXPECT_EQ(cpusOf(s), loop ? "2" : "0,1,3") << s.name;
    EXPECT_EQ(s.args.front(), "--robot") << s.name;  // appended, its own arguments untouched
  }
  EXPECT_EQ(cpusOf(plan.driver), "2");
  EXPECT_NE(p.describe().find("CPU 2"), std::string::npos) << p.describe();
}

TEST(CpuPlan, ThePingPongsBothEndsAreOnTheLoopCpuLikeTheBridgeAndTheController) {
  for (const char* n : {"sim_bridge", "robot_bridge", "controller", "udp_ping", "udp_pong",
                        "dds_ping", "dds_pong"})
    EXPECT_TRUE(tauguard::launch::onLoopPath(n)) << n;
  for (const char* n : {"collision_server", "monitor", "viz", "viz_client", "record", "obstacles"})
    EXPECT_FALSE(tauguard::launch::onLoopPath(n)) << n;
}

TEST(CpuPlan, WithoutAPlanNothingIsPlaced) {
  const CpuPlan none;
  EXPECT_FALSE(none.active());
  RunPlan plan;
  plan.services.push_back(tauguard::launch::service("collision_server", {}));
  plan.driver = tauguard::launch::service("sim_bridge", {});
  none.place(plan);
  EXPECT_EQ(cpusOf(plan.services[0]), "");
  EXPECT_EQ(cpusOf(plan.driver), "");
}

TEST(CpuPlan, RefusesACpuNotAllowedTheOnlyCpuAndASecondPlacement) {
  try {
    CpuPlan::split(5, {0, 1});
    FAIL() << "CPU 5 is not allowed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--loop-cpu 5: not a CPU this process may use (0,1)"),
              std::string::npos)
        << e.what();
  }
  try {
    CpuPlan::split(0, {0});
    FAIL() << "nothing left for the other processes";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the only CPU"), std::string::npos) << e.what();
  }
  try {
    CpuPlan::forLoopCpu(-1);
    FAIL() << "a negative CPU";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--loop-cpu -1: not a CPU number"), std::string::npos)
        << e.what();
  }
  RunPlan plan;
  plan.services.push_back(tauguard::launch::service("monitor", {"--cpus", "1"}));
  plan.driver = tauguard::launch::service("sim_bridge", {});
  try {
    CpuPlan::split(1, {0, 1}).place(plan);
    FAIL() << "the monitor already has --cpus";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("monitor already has --cpus"), std::string::npos)
        << e.what();
  }
}

TEST(CpuPlan, AllowedCpusAreTheCallersAffinityInOrder) {
  const std::vector<int> cpus = tauguard::node::allowedCpus();
  ASSERT_FALSE(cpus.empty());
  EXPECT_TRUE(std::is_sorted(cpus.begin(), cpus.end()));
}

}  // namespace

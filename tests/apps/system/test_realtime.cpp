// Issue 12's real-time test: the real processes (sim_bridge in real time at 1 kHz, the collision
// server, the controller answering each state at once) for 10 s on DDS domain 123, under
// SCHED_FIFO 20 with locked memory as on a robot (test_netns uses SCHED_FIFO too), without DDS
// Security (not what is tested here: its handshakes only slow the start).
// - Every state is answered within the budget at least 99 % of the time. The budget is the
//   command age, max_command_age_cycles periods (3 ms with config/bridge.yaml): a command that
//   arrives within it is still applied by the bridge (BridgeCore::offerAnswer), a later one is
//   stale, and a state never answered counts as late. The issue asks for a generous bound, not a
//   latency goal: the command budget (0.7 ms) or the period (1 ms) would make the test flaky on
//   a loaded 2-core CI machine; both fractions are printed. At default scheduling, time-shared
//   with the other processes of a loaded machine, a process is descheduled for tens of ms at
//   times and no budget short of that holds 99 % (docs/latency.md, "The real-time test", has
//   the margin measured with a busy loop on one core).
// - Contacts used are never older than the maximum age (2 states): the controller's own
//   accounting of the report age of every answer, and most answers used a report (else "never
//   older" says nothing).
// - The collision server gets each state only once its command is in (the deferred partition,
//   docs/dds.md): no answer used its own state's report, but for states whose command came
//   after the budget (the bridge then writes the state at the budget's end).
// The test's recorder reads only the reports: with it also reading joint_state and
// torque_command (a time-shared reader in this process) 2 of 8 runs under load had one stall of
// about 100 ms of the command and pair streams and fell to 98.6-98.9 %; without it 4 of 4 held
// 99.9 % (docs/latency.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "controller/scene.hpp"
#include "system_harness.hpp"

namespace tauguard::test {
namespace {

const std::string kJustin = source("config/robots/justin19.urdf");
const std::string kScene = source("config/scenes/exp2.yaml");

std::string readLog(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The recorder reads the reports only: a reader of the 1 kHz streams in this (time-shared) test
/// process would be a peer the real-time processes send every sample to.
node::RecordedStreams reportsOnly() {
  node::RecordedStreams s;
  s.joint_state = s.torque_command = false;
  return s;
}

TEST(RealTime, TenSecondsEveryStateAnsweredWithinTheCommandAgeAndContactsNeverTooOld) {
  System sys(123);
  dds::Recreatable<launch::RecorderParts> recorder("test recorder", [&](int attempt) {
    return std::make_unique<launch::RecorderParts>(
        Recorder::options(sys.domain()),
        attempt == 1 ? "test_recorder" : "test_recorder_" + std::to_string(attempt), 19,
        reportsOnly());
  });
  const controller::Scene scene = controller::loadScene(kScene, 19);
  constexpr long kSteps = 10000;  // 10 s at 1 kHz
  launch::RunPlan plan;
  const std::string rt = "--rt-priority", prio = "20", lock = "--lock-memory";
  plan.services = {
      launch::service("collision_server", {"--robot", "justin19", rt, prio, lock}),
      launch::service("controller", {"--robot", kJustin, "--scene", kScene, rt, prio, lock})};
  // The bridge waits for the joint_state readers of the server and the controller.
  plan.driver = launch::service(
      "sim_bridge", {"--robot", kJustin, "--q0", launch::joinNumbers(scene.q0),
                     "--wait-subscribers", "2", "--steps", std::to_string(kSteps), rt, prio, lock});
  plan.discovery_timeout = std::chrono::seconds(120);
  plan.max_wall_s = 10 + 240;
  const launch::RunOutcome out = launch::runSystem(sys.launcher(), recorder, plan);
  ASSERT_TRUE(out.ok()) << out.describe();

  // The bridge's account of its states (its exit line).
  const std::string bridge_log = readLog(sys.path("sim_bridge.log"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      bridge_log, m,
      std::regex("answered_within budget_us ([0-9]+) ([0-9]+) period_us ([0-9]+) ([0-9]+) "
                 "command_age_us ([0-9]+) ([0-9]+) of ([0-9]+) states")))
      << bridge_log;
  const double states = std::stod(m[7]), answered_in_budget = std::stod(m[2]);
  ASSERT_EQ(states, kSteps);
  const double in_budget = std::stod(m[2]) / states, in_period = std::stod(m[4]) / states,
               in_age = std::stod(m[6]) / states;
  std::printf(
      "states answered within the command budget (%s us) %.2f %%, the period (%s us) %.2f %%, "
      "the command age (%s us) %.2f %%\n",
      m[1].str().c_str(), 100 * in_budget, m[3].str().c_str(), 100 * in_period, m[5].str().c_str(),
      100 * in_age);
  EXPECT_GE(in_age, 0.99) << "states answered within the command age (" << m[5] << " us)";

  // The controller's account of the report ages its answers used (its exit line).
  const std::string controller_log = readLog(sys.path("controller.log"));
  ASSERT_TRUE(std::regex_search(
      controller_log, m,
      std::regex("contact_report_ages max ([0-9]+) of max_age ([0-9]+); answers by age 0..7\\+: "
                 "([0-9,]+); without a report ([0-9]+)")))
      << controller_log;
  const int max_age = std::stoi(m[2]);
  EXPECT_EQ(max_age, 2) << "the default maximum age";
  EXPECT_LE(std::stoi(m[1]), max_age) << "a report older than the maximum age was used";
  std::vector<double> by_age;
  std::stringstream list(m[3].str());
  for (std::string v; std::getline(list, v, ',');) by_age.push_back(std::stod(v));
  ASSERT_EQ(by_age.size(), 8u);
  double with_report = 0;
  for (std::size_t a = 0; a < by_age.size(); ++a) {
    if (static_cast<int>(a) > max_age) {
      EXPECT_EQ(by_age[a], 0) << "answers with a report of age " << a;
    }
    with_report += by_age[a];
  }
  const double without = std::stod(m[4]);
  EXPECT_LE(by_age[0], states - answered_in_budget)
      << "answers used their own state's report although the collision server gets each state "
         "only once its command is in (or its budget spent)";
  std::printf("answers by report age 0, 1, 2: %.0f, %.0f, %.0f; without a report %.0f\n", by_age[0],
              by_age[1], by_age[2], without);
  EXPECT_GE(with_report / (with_report + without), 0.9)
      << "most answers must use a report: the property says nothing otherwise";
}

}  // namespace
}  // namespace tauguard::test

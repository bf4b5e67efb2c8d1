// The bridge core's safety behaviour (DESIGN.md §5), without DDS or hardware.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "robot_bridge/bridge_core.hpp"
#include "services/common/yaml_params.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/robots.hpp"

namespace tauguard::bridge {
namespace {

class BridgeCoreTest : public ::testing::Test {
 protected:
  BridgeCoreTest() : model_(model::loadUrdfFile(test::sharedRobot("panda/panda_collision.urdf"))) {
    config_.torque_rate_limit = 1000.0;  // 1 Nm per cycle
    config_.ramp_time = 0.05;
    q_ = Eigen::VectorXd::Zero(model_.nv);
    q_[3] = -1.5;
    q_[5] = 1.5;
    qd_ = Eigen::VectorXd::Constant(model_.nv, 0.1);
    command_ = Eigen::VectorXd::Constant(model_.nv, 0.5);
  }
  Eigen::VectorXd safeTorque() {
    model::Data d(model_);
    model::forwardKinematics(model_, d, q_);
    return model::computeGravity(model_, d) - config_.safe_damping * qd_;
  }
  model::Model model_;
  BridgeConfig config_;
  Eigen::VectorXd q_, qd_, command_;
};

TEST_F(BridgeCoreTest, StartsSafeRampsToCommandContinuously) {
  BridgeCore core(model_, config_);
  core.beginCycle(0), core.update(q_, qd_);
  EXPECT_EQ(core.mode(), BridgeMode::Safe);
  Eigen::VectorXd prev = core.applied();
  const double step_limit = config_.torque_rate_limit * config_.period + 1e-12;
  bool reached_running = false;
  for (std::uint64_t seq = 1; seq < 400; ++seq) {
    core.beginCycle(seq);
    ASSERT_TRUE(core.offerCommand(seq, static_cast<std::uint32_t>(model_.nv), command_.data()));
    core.update(q_, qd_);
    EXPECT_LE((core.applied() - prev).cwiseAbs().maxCoeff(), step_limit) << "cycle " << seq;
    prev = core.applied();
    if (core.mode() == BridgeMode::Running) reached_running = true;
  }
  EXPECT_TRUE(reached_running);
  EXPECT_LE((core.applied() - command_).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(BridgeCoreTest, WatchdogEngagesWithinItsCyclesAndReportsIt) {
  BridgeCore core(model_, config_);
  std::uint64_t seq = 0;
  for (; seq < 300; ++seq) {
    core.beginCycle(seq);
    core.offerCommand(seq, static_cast<std::uint32_t>(model_.nv), command_.data());
    core.update(q_, qd_);
  }
  ASSERT_EQ(core.mode(), BridgeMode::Running);
  // The controller dies: no more commands.
  int cycles_to_safe = 0;
  while (core.mode() == BridgeMode::Running && cycles_to_safe < 10) {
    core.beginCycle(seq++), core.update(q_, qd_);
    ++cycles_to_safe;
  }
  EXPECT_EQ(core.mode(), BridgeMode::Safe);
  EXPECT_EQ(cycles_to_safe, config_.watchdog_cycles);
  EXPECT_EQ(core.watchdogTrips(), 1u);
  // The applied torque goes to the safe torque, rate limited.
  for (int i = 0; i < 200; ++i) core.beginCycle(seq++), core.update(q_, qd_);
  EXPECT_LE((core.applied() - safeTorque()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(BridgeCoreTest, InvalidCommandsAreDroppedAndCounted) {
  BridgeCore core(model_, config_);
  Eigen::VectorXd bad = command_;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(core.check(static_cast<std::uint32_t>(model_.nv), bad.data()), CommandCheck::NotFinite);
  EXPECT_FALSE(core.offerCommand(0, static_cast<std::uint32_t>(model_.nv), bad.data()));
  bad[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(core.offerCommand(0, static_cast<std::uint32_t>(model_.nv), bad.data()));
  EXPECT_EQ(core.check(3, command_.data()), CommandCheck::WrongSize);
  EXPECT_FALSE(core.offerCommand(0, 3, command_.data()));
  EXPECT_EQ(core.commandsInvalid(), 3u);
  for (std::uint64_t s = 0; s < 50; ++s) core.beginCycle(s), core.update(q_, qd_);
  EXPECT_EQ(core.mode(), BridgeMode::Safe);
  EXPECT_TRUE(core.applied().allFinite());
}

TEST_F(BridgeCoreTest, StaleCommandsAreIgnored) {
  BridgeCore core(model_, config_);
  for (std::uint64_t s = 0; s < 20; ++s) core.beginCycle(s), core.update(q_, qd_);
  EXPECT_FALSE(core.offerCommand(10, static_cast<std::uint32_t>(model_.nv), command_.data()));  // answers state 10, now 19
  EXPECT_FALSE(core.offerCommand(25, static_cast<std::uint32_t>(model_.nv), command_.data()));  // a state never sent
  EXPECT_EQ(core.commandsStale(), 2u);
}

TEST_F(BridgeCoreTest, SaturatesToEffortLimits) {
  config_.torque_rate_limit = 1e9;
  config_.ramp_time = 0.001;
  BridgeCore core(model_, config_);
  const Eigen::VectorXd huge = Eigen::VectorXd::Constant(model_.nv, 1e4);
  for (std::uint64_t s = 0; s < 10; ++s) {
    core.beginCycle(s);
    core.offerCommand(s, static_cast<std::uint32_t>(model_.nv), huge.data());
    core.update(q_, qd_);
  }
  for (int k = 0; k < model_.nv; ++k) EXPECT_DOUBLE_EQ(core.applied()[k], model_.joints[k].effort_limit);
  EXPECT_GT(core.saturatedCycles(), 0u);
}

TEST_F(BridgeCoreTest, UpdateAllocatesNothing) {
  BridgeCore core(model_, config_);
  core.beginCycle(0), core.update(q_, qd_);
  test::AllocationCounter::start();
  for (std::uint64_t s = 1; s < 20; ++s) {
    core.beginCycle(s);
    core.offerCommand(s, static_cast<std::uint32_t>(model_.nv), command_.data());
    core.update(q_, qd_);
  }
  EXPECT_EQ(test::AllocationCounter::stop(), 0);
}

TEST(BridgeConfig, BadValuesNameFileFieldReason) {
  const std::string path = ::testing::TempDir() + "/bridge_bad.yaml";
  auto write = [&](const char* text) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
  };
  write("bridge:\n  period: -0.001\n");
  try {
    loadBridgeConfig(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "bridge.period");
    EXPECT_NE(std::string(e.what()).find("must be > 0"), std::string::npos);
  }
  write("bridge:\n  watchdog_cycle: 3\n");
  try {
    loadBridgeConfig(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "bridge.watchdog_cycle");
    EXPECT_EQ(e.reason(), "unknown key");
  }
  EXPECT_NO_THROW(loadBridgeConfig(std::string(TAUGUARD_SOURCE_DIR) + "/config/bridge.yaml"));
}

}  // namespace
}  // namespace tauguard::bridge

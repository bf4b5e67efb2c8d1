// The bridge core's safety behaviour (DESIGN.md §5), without DDS or hardware.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/support/config_error.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/config/config_reader.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/robots.hpp"

namespace tauguard::bridge {
namespace {

class BridgeCoreTest : public ::testing::Test {
 protected:
  // The Panda of ../shared/robots: skipped (one line saying why) in a clone without it.
  void SetUp() override {
    TAUGUARD_SKIP_WITHOUT_SHARED(test::sharedPanda());
    model_ = model::loadUrdfFile(test::sharedPanda());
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
  EXPECT_FALSE(core.offerCommand(10, static_cast<std::uint32_t>(model_.nv),
                                 command_.data()));  // answers state 10, now 19
  EXPECT_FALSE(core.offerCommand(25, static_cast<std::uint32_t>(model_.nv),
                                 command_.data()));  // a state never sent
  EXPECT_EQ(core.commandsStale(), 2u);
}

TEST_F(BridgeCoreTest, CommandsAtTheEffortLimitsAreAppliedAboveThemInvalid) {
  config_.torque_rate_limit = 1e9;
  config_.ramp_time = 0.001;
  BridgeCore core(model_, config_);
  Eigen::VectorXd at_limit(model_.nv);
  for (int k = 0; k < model_.nv; ++k)
    at_limit[k] = (k % 2 ? -1.0 : 1.0) * model_.joints[k].effort_limit;
  for (std::uint64_t s = 0; s < 10; ++s) {
    core.beginCycle(s);
    ASSERT_TRUE(core.offerCommand(s, static_cast<std::uint32_t>(model_.nv), at_limit.data()));
    core.update(q_, qd_);
  }
  ASSERT_EQ(core.mode(), BridgeMode::Running);
  for (int k = 0; k < model_.nv; ++k) EXPECT_DOUBLE_EQ(core.applied()[k], at_limit[k]);
  EXPECT_EQ(core.commandsInvalid(), 0u);
  // Above a limit, on one joint, by 1e-6 relative or by far (an intruder's 1e6 Nm): invalid,
  // counted, never applied; the watchdog takes the robot to safe torque.
  std::uint64_t s = 10;
  for (int k = 0; k < model_.nv; ++k) {
    for (const double factor : {1.0 + 1e-6, 1e6 / model_.joints[k].effort_limit}) {
      Eigen::VectorXd above = at_limit;
      above[k] = -at_limit[k] * factor;
      core.beginCycle(s);
      EXPECT_EQ(core.check(static_cast<std::uint32_t>(model_.nv), above.data()),
                CommandCheck::AboveEffort)
          << "joint " << k << " x" << factor;
      EXPECT_EQ(core.offerAnswer(0, s, static_cast<std::uint32_t>(model_.nv), above.data()),
                Answer::Invalid);
      core.update(q_, qd_);
      ++s;
    }
  }
  const std::uint64_t offered = 2u * static_cast<std::uint64_t>(model_.nv);
  EXPECT_EQ(core.commandsInvalid(), offered);
  EXPECT_EQ(core.commandsAboveEffort(), offered);
  EXPECT_EQ(core.mode(), BridgeMode::Safe);
  EXPECT_LE(core.applied().cwiseAbs().maxCoeff(), 1e5);
  for (int k = 0; k < model_.nv; ++k)
    EXPECT_LE(std::abs(core.applied()[k]), model_.joints[k].effort_limit);
}

TEST_F(BridgeCoreTest, SafeTorqueIsStillSaturatedToEffortLimits) {
  // Gravity beyond a limit (a heavier payload than the URDF's): the safe torque saturates.
  model_.joints[1].effort_limit = 1.0;
  BridgeCore core(model_, config_);
  q_[1] = 1.0;  // the shoulder carries the arm
  for (std::uint64_t s = 0; s < 50; ++s) core.beginCycle(s), core.update(q_, qd_);
  ASSERT_GT(std::abs(safeTorque()[1]), 1.0);
  EXPECT_DOUBLE_EQ(std::abs(core.applied()[1]), 1.0);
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
    EXPECT_EQ(e.reason().rfind("unknown key (did you mean 'watchdog_cycles'?)", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(loadBridgeConfig(std::string(TAUGUARD_SOURCE_DIR) + "/config/bridge.yaml"));
}

// ---- Answer selection: which torque_command is applied for which state --------------------

TEST_F(BridgeCoreTest, TheCommandAnsweringThisCycleEndsTheWait) {
  BridgeCore core(model_, config_);
  core.beginSession(42);
  core.beginCycle(7);
  const auto n = static_cast<std::uint32_t>(model_.nv);
  EXPECT_EQ(core.offerAnswer(42, 7, n, command_.data()), Answer::Current);
  core.beginCycle(8);
  EXPECT_EQ(core.offerAnswer(42, 7, n, command_.data()),
            Answer::Older);  // late, within max age: applied
  core.beginCycle(7 + static_cast<std::uint64_t>(config_.max_command_age_cycles) + 1);
  EXPECT_EQ(core.offerAnswer(42, 7, n, command_.data()),
            Answer::Stale);  // too old: counted, ignored
  EXPECT_EQ(core.commandsStale(), 1u);
}

TEST_F(BridgeCoreTest, AnswersToStatesThisBridgeDidNotSendAreForeign) {
  BridgeCore core(model_, config_);
  core.beginSession(42);
  core.beginCycle(100);
  const auto n = static_cast<std::uint32_t>(model_.nv);
  EXPECT_EQ(core.offerAnswer(41, 100, n, command_.data()),
            Answer::Foreign);  // a previous bridge's state 100
  EXPECT_EQ(core.offerAnswer(42, 101, n, command_.data()),
            Answer::Foreign);  // a state ahead of this cycle
  EXPECT_EQ(core.commandsForeign(), 2u);
  EXPECT_EQ(core.commandsStale(), 0u);
  // Not applied: the core stays in safe torque as without any command.
  for (std::uint64_t s = 100; s < 100 + 10; ++s) {
    core.beginCycle(s);
    core.offerAnswer(41, s, n, command_.data());
    core.update(q_, qd_);
  }
  EXPECT_EQ(core.mode(), BridgeMode::Safe);
  EXPECT_LE((core.applied() - safeTorque()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(BridgeCoreTest, InvalidIsDecidedBeforeSessionAndAge) {
  BridgeCore core(model_, config_);
  core.beginSession(42);
  core.beginCycle(5);
  Eigen::VectorXd bad = command_;
  bad[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(core.offerAnswer(41, 9, static_cast<std::uint32_t>(model_.nv), bad.data()),
            Answer::Invalid);  // foreign and ahead, but invalid first
  EXPECT_EQ(core.offerAnswer(42, 5, 2, command_.data()), Answer::Invalid);
  EXPECT_EQ(core.commandsInvalid(), 2u);
  EXPECT_EQ(core.commandsForeign(), 0u);
}

TEST_F(BridgeCoreTest, AnswerSelectionAllocatesNothing) {
  BridgeCore core(model_, config_);
  core.beginSession(42);
  core.beginCycle(0), core.update(q_, qd_);
  Eigen::VectorXd bad = command_;
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  const auto n = static_cast<std::uint32_t>(model_.nv);
  test::AllocationCounter::start();
  for (std::uint64_t s = 1; s < 20; ++s) {
    core.beginCycle(s);
    core.offerAnswer(42, s, n, bad.data());
    core.offerAnswer(41, s, n, command_.data());
    core.offerAnswer(42, s + 1, n, command_.data());
    core.offerAnswer(42, s, n, command_.data());
    AnswerWait wait(config_, s % 2 == 0, 0);
    wait.resendDue(60'000'000);
    core.update(q_, qd_);
  }
  EXPECT_EQ(test::AllocationCounter::stop(), 0);
  EXPECT_EQ(core.mode(), BridgeMode::Ramping);  // the valid answers were applied
}

TEST(AnswerWait, LockstepOffersTheStateAgainEvery50msUntilTheTimeoutAndCountsAnOverrun) {
  BridgeConfig c;
  c.lockstep_timeout = 0.2;
  AnswerWait w(c, true, 1'000'000'000);
  EXPECT_TRUE(w.deferredDue(1'000'000'000));  // lockstep: the collision server's state at once
  EXPECT_FALSE(w.expired(1'000'000'000));
  EXPECT_FALSE(w.resendDue(1'049'999'999));
  EXPECT_EQ(w.blockNs(1'000'000'000), AnswerWait::kResendNs);
  EXPECT_TRUE(w.resendDue(1'050'000'000));
  EXPECT_FALSE(w.resendDue(1'050'000'001));  // the next one 50 ms later
  EXPECT_EQ(w.blockNs(1'060'000'000), 40'000'000);
  EXPECT_TRUE(w.resendDue(1'100'000'000));
  EXPECT_TRUE(w.resendDue(1'190'000'000));
  EXPECT_EQ(w.blockNs(1'190'000'000), 10'000'000);  // bounded by the timeout
  EXPECT_TRUE(w.expired(1'200'000'000));
  EXPECT_TRUE(w.overrun(false));
  EXPECT_FALSE(w.overrun(true));
}

TEST(AnswerWait, RealTimeWaitsTheBudgetWithoutResendOrOverrun) {
  BridgeConfig c;
  c.command_budget = 0.0007;
  AnswerWait w(c, false, 0);
  EXPECT_EQ(w.blockNs(0), 300'000);  // the deferred state's bound first (next test)
  EXPECT_TRUE(w.deferredDue(300'000));
  EXPECT_EQ(w.blockNs(0), 700'000);
  EXPECT_FALSE(w.resendDue(699'999));
  EXPECT_FALSE(w.expired(699'999));
  EXPECT_TRUE(w.expired(700'000));
  EXPECT_FALSE(w.resendDue(10'000'000'000));
  EXPECT_FALSE(w.overrun(false));  // real time: missing commands are the watchdog's
}

TEST(AnswerWait, TheDeferredStateIsDueOnceAtItsBoundOrWhenTheWaitEnds) {
  // Real time: the collision server's copy of the state goes out deferred_state_within after
  // the state at the latest (the caller writes it earlier once the command is in: pending), and
  // the wait blocks no longer than that bound while it is due.
  BridgeConfig c;
  c.command_budget = 0.0007;
  c.deferred_state_within = 0.0003;
  AnswerWait w(c, false, 1'000'000);
  EXPECT_EQ(w.blockNs(1'000'000), 300'000);
  EXPECT_FALSE(w.deferredDue(1'299'999));
  EXPECT_TRUE(w.deferredDue(1'300'000));
  EXPECT_FALSE(w.deferredDue(1'300'001));    // once
  EXPECT_EQ(w.blockNs(1'300'000), 400'000);  // then the budget's end
  EXPECT_FALSE(w.deferredPending());
  // The command came first: the state is still pending, once.
  AnswerWait answered(c, false, 0);
  EXPECT_TRUE(answered.deferredPending());
  EXPECT_FALSE(answered.deferredPending());
  EXPECT_FALSE(answered.deferredDue(10'000'000));
  // Lockstep: at once (the same-state form waits for the state's own report).
  AnswerWait lockstep(c, true, 5'000'000);
  EXPECT_TRUE(lockstep.deferredDue(5'000'000));
  // 0: with the controller's state, before the wait (--state-to-collision-early).
  c.deferred_state_within = 0;
  AnswerWait early(c, false, 7'000'000);
  EXPECT_TRUE(early.deferredDue(7'000'000));
}

// Issue 11 §2: a misspelled key, a key given twice, a zero period: errors with file, line, field.
TEST(BridgeConfig, SilentAcceptanceCasesAreErrorsWithTheirLine) {
  const std::string path = ::testing::TempDir() + "/bridge_strict.yaml";
  auto expectError = [&](const char* text, int line, const std::string& field,
                         const std::string& reason) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
    tauguard::test::expectConfigError([&] { loadBridgeConfig(path); }, path, line, field, reason);
  };
  expectError("bridge:\n  period: 0.001\n  ramp_tme: 0.3\n", 3, "bridge.ramp_tme",
              "did you mean 'ramp_time'?");
  expectError("bridge:\n  period: 0.001\nbrdge:\n  ramp_time: 0.3\n", 3, "brdge",
              "did you mean 'bridge'?");
  // yaml-cpp would keep the first (1 ms): the bridge would run at another rate than written.
  expectError("bridge:\n  period: 0.001\n  period: 0.002\n", 3, "bridge.period",
              "duplicate key (first given at line 2");
  expectError("bridge:\n  period: 0\n", 2, "bridge.period", "must be > 0, got 0");
  expectError("bridge:\n  watchdog_cycles: 0\n", 2, "bridge.watchdog_cycles",
              "must be an integer in 1..1000, got 0");
  expectError("bridge:\n  period: 0.001\n  command_budget: 0.002\n", 3, "bridge.command_budget",
              "must be shorter than bridge.period");
  expectError("bridge:\n  command_budget: 0.0005\n  deferred_state_within: 0.0006\n", 3,
              "bridge.deferred_state_within", "must not exceed bridge.command_budget");
  expectError("bridge:\n  deferred_state_within: -0.1\n", 2, "bridge.deferred_state_within",
              ">= 0");
  // A file without the bridge section is not silently the defaults.
  expectError("# nothing\n", 1, "bridge", "missing (required)");
}

}  // namespace
}  // namespace tauguard::bridge

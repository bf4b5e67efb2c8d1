// Exp. #1 as the real processes: tauguard_sim_bridge --lockstep --lock-joints ... --dq0 ...,
// tauguard_collision_server, tauguard_controller --lockstep, one set per zeta, one after the
// other on DDS domain 228, recorded over DDS. The issue's properties hold on the processes' run,
// and lockstep gives the in-process numbers.
//
// Domain: this test was to use ids 251-256, but Fast DDS domain ids end at 232 (the UDP port of
// domain d is 7400 + 250 d; participant.cpp refuses more). 228 is used by no other test (201-206
// security, 211-216 system, 221 exp2, 225 faults, 231-232 netns).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "apps/experiments/humanoid.hpp"

using namespace tauguard::experiments;

namespace {
constexpr int kDomain = 228;

int runBridge(const std::string& args) {
  const std::string cmd = std::string(TAUGUARD_BINARY_DIR) +
                          "/tauguard_sim_bridge --robot " TAUGUARD_SOURCE_DIR
                          "/config/robots/justin19.urdf --domain " +
                          std::to_string(kDomain) + " --steps 1 " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST(ExperimentExp1Services, BridgeRefusesBadBrakesAndThrows) {
  EXPECT_EQ(runBridge("--lock-joints nosuch_joint"), 2);
  EXPECT_EQ(runBridge("--lock-joints 'torso_*,'"), 2);
  EXPECT_EQ(runBridge("--dq0 1,2,3"), 2);
  // A locked joint cannot move: a velocity for it is a usage error.
  EXPECT_EQ(runBridge("--lock-joints torso_joint_1 --dq0 1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0"),
            2);
}

TEST(ExperimentExp1Services, IssuePropertiesHoldAndMatchInProcess) {
  Exp1Params p;
  p.mode.services = true;
  p.mode.domain = kDomain;
  p.mode.bin_dir = TAUGUARD_BINARY_DIR;
  p.mode.timeout_s = 40;  // per zeta (a run takes 3-8 s)
  const Exp1Data s = computeExp1(p);
  ASSERT_EQ(s.runs.size(), 4u);
  for (const auto& r : s.runs) {
    SCOPED_TRACE(r.zeta);
    EXPECT_EQ(r.run.mode, "services");
    EXPECT_EQ(r.run.bridge_overruns, 0);
    EXPECT_LE(r.run.states_missing, r.run.steps / 20);
    EXPECT_GE(r.run.commands_compared, r.run.steps * 9 / 10);
    EXPECT_EQ(r.run.commands_not_fresh, 0);
    EXPECT_LE(r.run.max_command_difference, 1e-9)
        << "the processes' commands differ from the law on their states";
    EXPECT_NEAR(r.kinetic_energy0, p.kinetic_energy, 1e-5)
        << "the bridge starts with the throw (--dq0)";  // 1e-9 unless state 0 was lost
    // No contact of the volumes.
    EXPECT_GT(r.min_hand_distance, 0.0);
    EXPECT_GT(r.min_any_distance, 0.0);
    EXPECT_LT(r.min_hand_distance, 0.15);
    EXPECT_TRUE(r.entered && r.left);
  }
  const auto& u = s.runs.front();
  // No energy taken out at zeta = 0; the rebound within 10 % of the impact.
  EXPECT_LE(u.energy_drift, 0.01 * u.kinetic_energy0);
  ASSERT_GT(u.impact_speed, 0.0);
  EXPECT_NEAR(u.rebound_speed, u.impact_speed, 0.1 * u.impact_speed);
  for (std::size_t i = 1; i < s.runs.size(); ++i) {
    SCOPED_TRACE(s.runs[i].zeta);
    EXPECT_GT(s.runs[i].min_hand_distance,
              s.runs[i - 1].min_hand_distance);  // penetration shrinks as zeta grows
    EXPECT_LT(s.runs[i].rebound_speed, s.runs[i - 1].rebound_speed);  // the rebound slows down
  }
  // Lockstep is deterministic: the in-process numbers (up to a state the best-effort recorder
  // lost).
  const Exp1Data i = computeExp1();
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    SCOPED_TRACE(s.runs[k].zeta);
    EXPECT_NEAR(s.runs[k].min_hand_distance, i.runs[k].min_hand_distance, 1e-6);
    EXPECT_NEAR(s.runs[k].impact_speed, i.runs[k].impact_speed, 1e-4);
    EXPECT_NEAR(s.runs[k].rebound_speed, i.runs[k].rebound_speed, 1e-4);
    EXPECT_NEAR(s.runs[k].absorbed_energy, i.runs[k].absorbed_energy, 1e-3);
    std::printf(
        "exp1 services zeta %.1f: %.1f s wall, %ld states missing, max command difference %.2e Nm; "
        "min hand distance %.6f (inproc %.6f), "
        "impact %.4f rebound %.4f m/s (inproc %.4f %.4f)\n",
        s.runs[k].zeta, s.runs[k].run.wall_s, s.runs[k].run.states_missing,
        s.runs[k].run.max_command_difference, s.runs[k].min_hand_distance,
        i.runs[k].min_hand_distance, s.runs[k].impact_speed, s.runs[k].rebound_speed,
        i.runs[k].impact_speed, i.runs[k].rebound_speed);
  }
}

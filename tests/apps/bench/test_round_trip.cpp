// The latency benchmark's pure parts (docs/latency.md): the watchdog's runs of missed cycles
// against the bridge core itself, the ping's cycle rules, the blocks and the ratios' median.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "apps/bench/round_trip.hpp"
#include "robot_bridge/bridge_core.hpp"
#include "services/latency/watchdog_runs.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard::bench {
namespace {

using latency::MissRuns;

// The reference is the bridge core: the same fresh/missed sequence fed to BridgeCore (a valid
// command offered in a fresh cycle, none in a missed one) trips it exactly trips(W) times.
TEST(MissRuns, TripsEqualTheBridgeCoresWatchdogForEveryWatchdogCycles) {
  const model::Model model =
      model::loadUrdfFile(std::string(TAUGUARD_SOURCE_DIR) + "/config/robots/justin19.urdf");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv), qd = q;
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv);
  std::mt19937 rng(12);
  for (int w : {1, 2, 3, 4, 6}) {
    for (double p_miss : {0.05, 0.4, 0.7}) {
      bridge::BridgeConfig config;
      config.watchdog_cycles = w;
      config.ramp_time = 0.01;  // ramps of 10 cycles: trips in Ramping are exercised too
      bridge::BridgeCore core(model, config);
      MissRuns runs;
      std::bernoulli_distribution miss(p_miss);
      // Starts with misses: the bridge is in safe torque before its first command, no trip.
      for (std::uint64_t k = 0; k < 3000; ++k) {
        const bool fresh = k >= 7 && !miss(rng);
        core.beginCycle(k);
        if (fresh) {
          ASSERT_TRUE(core.offerCommand(k, static_cast<std::uint32_t>(model.nv), tau.data()));
        }
        core.update(q, qd);
        runs.cycle(fresh);
      }
      EXPECT_EQ(runs.trips(w), core.watchdogTrips()) << "W " << w << " p_miss " << p_miss;
      if (p_miss >= 0.4) {  // enough runs of every length tested to trip (not vacuous)
        EXPECT_GT(core.watchdogTrips(), 5u) << "W " << w << " p_miss " << p_miss;
      }
    }
  }
}

TEST(MissRuns, CountsRunsByLengthAndFormatsAndParsesThem) {
  MissRuns m;
  // Before the first fresh cycle nothing counts; then runs of 2, 1, 3 (the last one open).
  for (bool f : {false, false, true, false, false, true, false, true, false, false, false})
    m.cycle(f);
  EXPECT_EQ(m.cycles(), 9u);
  EXPECT_EQ(m.missed(), 6u);
  EXPECT_EQ(m.runs(2), 1u);
  EXPECT_EQ(m.runs(1), 1u);
  EXPECT_EQ(m.openRun(), 3);
  EXPECT_EQ(m.trips(1), 3u);
  EXPECT_EQ(m.trips(2), 2u);
  EXPECT_EQ(m.trips(3), 1u);
  EXPECT_EQ(m.trips(4), 0u);
  EXPECT_EQ(m.format(), "cycles 9 missed 6 runs 1:1 2:1 3:1");
  const MissRuns back = MissRuns::parse(m.format());
  for (int w = 1; w <= 5; ++w) EXPECT_EQ(back.trips(w), m.trips(w));
  EXPECT_EQ(back.missed(), 6u);
  EXPECT_THROW(MissRuns::parse("cycles 9 missed 5 runs 1:1 2:1 3:1"), std::invalid_argument);
  EXPECT_THROW(MissRuns::parse("cycles 9 missed 1 runs 1"), std::invalid_argument);
  EXPECT_THROW(MissRuns::parse("cycles 9 missed 65 runs 65:1"), std::invalid_argument);
  EXPECT_THROW(MissRuns::parse("cycles x"), std::invalid_argument);
  EXPECT_THROW(m.trips(0), std::invalid_argument);
}

TEST(MissRuns, RunsLongerThanTheLastBinStillTripAndMergeAddsBlocks) {
  MissRuns m;
  m.cycle(true);
  for (int k = 0; k < 100; ++k) m.cycle(false);
  m.cycle(true);
  EXPECT_EQ(m.trips(64), 1u);
  EXPECT_EQ(m.missed(), 100u);
  EXPECT_EQ(MissRuns::parse(m.format()).trips(64), 1u);  // lengths > 64 share the last bin
  MissRuns total;
  total.merge(m);
  MissRuns open;
  open.cycle(true), open.cycle(false), open.cycle(false);
  total.merge(open);
  EXPECT_EQ(total.trips(2), 2u);
  EXPECT_EQ(total.cycles(), m.cycles() + 3);
}

TEST(PingCycles, OnTimeLateAndLostAnswersAsTheBridgeCountsThem) {
  PingCycles c(3);
  // Cycle 0: answered on time.
  c.begin(0);
  EXPECT_TRUE(c.answer(0, 100'000, true));
  c.end();
  // Cycle 1: nothing arrives within its wait. Its answer arrives in cycle 2 and feeds the
  // watchdog there (an older command within max age, as in the bridge), but is not on time.
  c.begin(1);
  c.end();
  c.begin(2);
  EXPECT_FALSE(c.answer(1, 1'100'000, true));  // late answer of 1: not the wait's end
  EXPECT_FALSE(c.answer(2, 750'000, false));   // 2's own, after the budget: late
  c.end();
  // Cycles 3..6: nothing at all; 7: an answer to 3 is older than max age 3 -> not fresh.
  for (std::uint64_t k = 3; k <= 6; ++k) c.begin(k), c.end();
  c.begin(7);
  EXPECT_FALSE(c.answer(3, 4'000'000, true));
  EXPECT_FALSE(c.answer(9, 1, true));  // a ping not sent yet: ignored
  c.end();
  c.begin(8);
  EXPECT_TRUE(c.answer(8, 200'000, true));
  c.end();
  EXPECT_EQ(c.cycles(), 9u);
  EXPECT_EQ(c.onTime(), 2u);
  EXPECT_EQ(c.answered(), 5u);  // 0, 1, 2, 3, 8
  EXPECT_EQ(c.roundTrips().count(), 5u);
  EXPECT_EQ(c.roundTrips().maxUs(), 4000.0);
  // Watchdog freshness: cycles 0 (fresh), 1 (miss), 2 (fresh: answer 1), 3..7 (5 misses), 8.
  EXPECT_EQ(c.watchdog().missed(), 6u);
  EXPECT_EQ(c.watchdog().trips(3), 1u);
  EXPECT_EQ(c.watchdog().trips(6), 0u);
  // Late or lost round trips: 1..7 in a row (7), then 8 on time.
  EXPECT_EQ(c.late().missed(), 7u);
  EXPECT_EQ(c.late().trips(7), 1u);
  EXPECT_EQ(c.late().trips(8), 0u);
}

TEST(Blocks, CountMedianAndRatios) {
  EXPECT_EQ(blockCount(60, 5), 6);
  EXPECT_EQ(blockCount(4, 5), 1);
  EXPECT_EQ(blockCount(30, 5), 3);
  EXPECT_THROW(blockCount(0, 5), std::invalid_argument);
  EXPECT_THROW(blockCount(10, 0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median({7}), 7);
  EXPECT_THROW(median({}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(perMinute(3, 60000, 0.001), 3.0);
  EXPECT_DOUBLE_EQ(perMinute(1, 30000, 0.001), 2.0);
  EXPECT_DOUBLE_EQ(perMinute(1, 0, 0.001), 0.0);
  std::vector<BlockFigures> b(3);
  b[0].dds_p50 = 100, b[0].e2e_p50 = 150, b[0].udp_p50 = 50;
  b[1].dds_p50 = 200, b[1].e2e_p50 = 220, b[1].udp_p50 = 40;
  b[2].dds_p50 = 100, b[2].e2e_p50 = 300, b[2].udp_p50 = 20;
  // Per block 1.5, 1.1, 3.0: the median 1.5, not the ratio of medians (200/100 = 2).
  EXPECT_DOUBLE_EQ(medianRatio(b, &BlockFigures::e2e_over_dds_p50), 1.5);
  EXPECT_DOUBLE_EQ(medianRatio(b, &BlockFigures::dds_over_udp_p50), 5.0);
}

TEST(BridgeWatchdog, ReadsTheLastExitLineOfABridgeLog) {
  const std::string log =
      "[info] 19 DOF, real time\n"
      "[info] watchdog trips 1 safe-torque cycles 4 miss runs: cycles 10 missed 2 runs 2:1\n"
      "[info] restarted\n"
      "[info] watchdog trips 2 safe-torque cycles 9 miss runs: cycles 100 missed 8 runs 1:2 3:2\n";
  const BridgeWatchdog b = parseBridgeWatchdog(log);
  EXPECT_EQ(b.trips, 2u);
  EXPECT_EQ(b.safe_cycles, 9u);
  EXPECT_EQ(b.runs.cycles(), 100u);
  EXPECT_EQ(b.runs.trips(3), 2u);
  EXPECT_THROW(parseBridgeWatchdog("no such line\n"), std::invalid_argument);
  EXPECT_THROW(parseBridgeWatchdog("watchdog trips 1 safe cycles 4 miss runs: cycles 1 missed 0 "
                                   "runs\n"),
               std::invalid_argument);
  // More trips than runs of missed cycles: not a bridge's line.
  EXPECT_THROW(parseBridgeWatchdog("watchdog trips 3 safe-torque cycles 4 miss runs: cycles 9 "
                                   "missed 1 runs 1:1\n"),
               std::invalid_argument);
}

TEST(BridgeE2e, ReadsTheExitLine) {
  const BridgeE2e e = parseBridgeE2e(
      "[x] [sim_bridge] [info] e2e_all count 998 p50_us 312 p99_us 901 max_us 2301.5 over_1ms 7 "
      "cycles 1000 overruns 2\n");
  EXPECT_EQ(e.count, 998u);
  EXPECT_DOUBLE_EQ(e.p50_us, 312);
  EXPECT_DOUBLE_EQ(e.p99_us, 901);
  EXPECT_DOUBLE_EQ(e.max_us, 2301.5);
  EXPECT_EQ(e.over_1ms, 7u);
  EXPECT_EQ(e.cycles, 1000u);
  EXPECT_EQ(e.overruns, 2u);
  EXPECT_THROW(parseBridgeE2e("e2e_all count 9 p50_us 1\n"), std::invalid_argument);
  EXPECT_THROW(parseBridgeE2e("nothing\n"), std::invalid_argument);
}

}  // namespace
}  // namespace tauguard::bench

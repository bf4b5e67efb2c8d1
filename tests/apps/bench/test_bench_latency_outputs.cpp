// `tauguard bench latency` as a user runs it (docs/latency.md): a short run of two blocks, its
// JSON fields present and consistent with each other (per-block ratios from the block's own
// figures, medians of them, the bridge's own trip count equal to the one its runs of missed
// cycles give, goals that say whether value <= bound). Figures are not asserted: a benchmark.
// DDS domain 181.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "tests/support/tauguard_command.hpp"

namespace {

using ::tauguard::test::CommandResult;

/// Runs `tauguard ARGS` (tests/support/tauguard_command.hpp).
CommandResult tauguard(const std::string& args) {
  return ::tauguard::test::runTauguard(args);
}

void expectRoundTrip(const YAML::Node& p, const std::string& what) {
  ASSERT_TRUE(p.IsMap()) << what;
  for (const char* k : {"p50", "p99", "max", "cycles", "count", "lost", "late_or_lost",
                        "watchdog_trips", "watchdog_trips_per_min", "late_runs"})
    EXPECT_TRUE(p[k].IsDefined()) << what << "." << k;
  EXPECT_GT(p["p50"].as<double>(), 0.0) << what;
  EXPECT_LE(p["p50"].as<double>(), p["p99"].as<double>()) << what;
  EXPECT_LE(p["p99"].as<double>(), p["max"].as<double>()) << what;
  EXPECT_LE(p["lost"].as<long>(), p["late_or_lost"].as<long>()) << what;
  EXPECT_LE(p["late_or_lost"].as<long>(), p["cycles"].as<long>()) << what;
  // Consecutive late or lost round trips include every run the bridge's rule would trip on.
  EXPECT_LE(p["watchdog_trips"].as<long>(), p["late_runs"].as<long>()) << what;
}

TEST(BenchLatencyOutputs, BadBlockIsAUsageError) {
  const CommandResult r = tauguard("bench latency --block 0");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--block"), std::string::npos) << r.err;
}

TEST(BenchLatencyOutputs, ALoopCpuThisProcessMayNotUseIsAUsageError) {
  const CommandResult r = tauguard("bench latency --loop-cpu 1000");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--loop-cpu 1000: not a CPU this process may use"), std::string::npos)
      << r.err;
}

TEST(BenchLatencyOutputs, TwoBlocksReportConsistentRatiosTripsAndGoals) {
  const CommandResult r = tauguard("bench latency --duration 4 --block 1 --domain 181 --json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const YAML::Node j = YAML::Load(r.out);
  EXPECT_TRUE(j["loop_cpu"].IsNull()) << "no CPU plan unless --loop-cpu";
  ASSERT_TRUE(j["blocks"].IsSequence()) << r.out;
  ASSERT_EQ(j["blocks"].size(), 2u) << r.out;
  const int wd = j["watchdog_cycles"].as<int>();
  std::vector<double> r50;
  for (const YAML::Node& b : j["blocks"]) {
    expectRoundTrip(b["udp_round_trip_us"], "udp");
    expectRoundTrip(b["raw_round_trip_us"], "dds");
    EXPECT_EQ(b["udp_round_trip_us"]["cycles"].as<long>(), 1000);
    EXPECT_EQ(b["raw_round_trip_us"]["cycles"].as<long>(), 1000);
    const YAML::Node e = b["e2e_us"];
    EXPECT_EQ(e["cycles"].as<long>(), 1000);
    EXPECT_EQ(e["cycles_without_command"].as<long>(),
              e["cycles"].as<long>() - e["count"].as<long>());
    // Every trip puts the bridge in safe torque for at least the cycle it trips in.
    EXPECT_GE(e["safe_torque_cycles"].as<long>(), e["watchdog_trips"].as<long>());
    const double ratio = e["p50"].as<double>() / b["raw_round_trip_us"]["p50"].as<double>();
    EXPECT_NEAR(b["e2e_over_dds_p50"].as<double>(), ratio, 1e-9 * ratio);
    EXPECT_NEAR(
        b["dds_over_udp_p50"].as<double>(),
        b["raw_round_trip_us"]["p50"].as<double>() / b["udp_round_trip_us"]["p50"].as<double>(),
        1e-9 * ratio);
    r50.push_back(ratio);
  }
  EXPECT_NEAR(j["median_ratios"]["e2e_over_dds_p50"].as<double>(), 0.5 * (r50[0] + r50[1]),
              1e-9 * r50[0]);
  // The bridge's own trip count equals the one its logged runs of missed cycles give at its
  // watchdog_cycles (two independent counts of the same thing).
  const YAML::Node table = j["watchdog_table"];
  ASSERT_TRUE(table.IsSequence());
  ASSERT_GE(table.size(), static_cast<std::size_t>(wd));
  EXPECT_EQ(table[wd - 1]["watchdog_cycles"].as<int>(), wd);
  EXPECT_DOUBLE_EQ(table[wd - 1]["pipeline_trips_per_min"].as<double>(),
                   j["e2e_us"]["watchdog_trips_per_min"].as<double>());
  EXPECT_DOUBLE_EQ(table[wd - 1]["pingpong_trips_per_min"].as<double>(),
                   j["raw_round_trip_us"]["watchdog_trips_per_min"].as<double>());
  for (std::size_t c = 1; c < table.size(); ++c)  // a longer watchdog trips no more often
    EXPECT_LE(table[c]["pipeline_trips_per_min"].as<double>(),
              table[c - 1]["pipeline_trips_per_min"].as<double>());
  for (const char* g : {"dds_over_udp_p50", "e2e_over_dds_p50", "e2e_over_dds_p99",
                        "unanswered_fraction", "pipeline_trips_per_min"}) {
    const YAML::Node goal = j["goals"][g];
    ASSERT_TRUE(goal.IsMap()) << g;
    EXPECT_EQ(goal["met"].as<bool>(), goal["value"].as<double>() <= goal["bound"].as<double>())
        << g;
  }
}

}  // namespace

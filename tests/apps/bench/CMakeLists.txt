# The latency benchmark's pure parts (ping cycles, watchdog runs against the bridge core, blocks,
# ratios) and a short run of `tauguard bench latency` (domains 180-189).
tauguard_add_test(test_round_trip SOURCES test_round_trip.cpp
  LIBS tauguard::round_trip tauguard::bridge tauguard::model)
tauguard_add_test(test_bench_latency_outputs SOURCES test_bench_latency_outputs.cpp LIBS yaml-cpp tauguard::test_support)
add_dependencies(test_bench_latency_outputs tauguard)

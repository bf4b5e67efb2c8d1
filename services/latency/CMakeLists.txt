add_library(tauguard_latency latency_histogram.cpp watchdog_runs.cpp)
add_library(tauguard::latency ALIAS tauguard_latency)
target_include_directories(tauguard_latency PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_latency PRIVATE ${TAUGUARD_WARNINGS})

add_library(tauguard_node node_runtime.cpp process.cpp realtime.cpp system_recorder.cpp)
target_include_directories(tauguard_node PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_node PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_node PUBLIC tauguard_dds tauguard_latency spdlog::spdlog)

# Fast DDS plumbing shared by every process: participant from XML profiles, typed endpoints.
add_library(tauguard_dds participant.cpp)
target_include_directories(tauguard_dds PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_dds PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_dds PUBLIC tauguard_msgs tauguard_common fastrtps fastcdr)

# The raw Fast DDS baseline of the latency benchmark.
add_executable(tauguard_pingpong pingpong_main.cpp)
target_compile_options(tauguard_pingpong PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_pingpong PRIVATE tauguard_node)

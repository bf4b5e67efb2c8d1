# Process runtime: signals, logging, real-time options, latency reports, child processes.
add_library(tauguard_node node_runtime.cpp process.cpp realtime.cpp identity.cpp)
add_library(tauguard::node ALIAS tauguard_node)
target_include_directories(tauguard_node PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_node PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_node PUBLIC tauguard::dds tauguard::latency tauguard::model spdlog::spdlog)

# The obstacles topic and environment pairs between IDL and the collision engine's types.
add_library(tauguard_obstacle_messages obstacle_messages.cpp)
add_library(tauguard::obstacle_messages ALIAS tauguard_obstacle_messages)
target_include_directories(tauguard_obstacle_messages PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_obstacle_messages PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_obstacle_messages PUBLIC tauguard::msgs tauguard::collision_geometry)

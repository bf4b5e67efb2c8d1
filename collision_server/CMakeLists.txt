# The distance query (pure library, no DDS): culling and the n_p most critical pairs of the
# collision model (services/collision) at a configuration (tauguard::collision).
add_library(tauguard_collision distance_query.cpp environment_query.cpp)
add_library(tauguard::collision ALIAS tauguard_collision)
target_include_directories(tauguard_collision PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_collision PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_collision
  PUBLIC tauguard::collision_model tauguard::collision_geometry tauguard::model Eigen3::Eigen)

# The process: the library behind DDS.
add_executable(tauguard_collision_server collision_server_node.cpp)
target_compile_options(tauguard_collision_server PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_collision_server PRIVATE tauguard::collision tauguard::node tauguard::obstacle_messages)

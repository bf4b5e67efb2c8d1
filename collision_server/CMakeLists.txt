# Collision distance engine (pure library, no DDS): volumes, closed-form distances,
# collision model loading, the distance query, `tauguard inspect distances`, benchmarks.

get_filename_component(TAUGUARD_COLLISION_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

add_library(tauguard_collision_geometry
  geometry/ssv_distance.cpp
  geometry/volume.cpp)
target_include_directories(tauguard_collision_geometry PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_collision_geometry PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_collision_geometry PUBLIC Eigen3::Eigen fcl)

if(TARGET tauguard_model)
  add_library(tauguard_collision
    collision_model.cpp
    distance_query.cpp
    inspect_distances.cpp)
  target_include_directories(tauguard_collision PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_options(tauguard_collision PRIVATE ${TAUGUARD_WARNINGS})
  target_link_libraries(tauguard_collision
    PUBLIC tauguard_collision_geometry tauguard_model Eigen3::Eigen fcl
    PRIVATE yaml-cpp tinyxml2::tinyxml2)
  target_compile_definitions(tauguard_collision PRIVATE TAUGUARD_SOURCE_DIR="${TAUGUARD_COLLISION_ROOT}")

  # Benchmarks: an OBJECT library (BENCHMARK(...) registrations, no main) linked into
  # `tauguard bench`, and a standalone runner.
  add_library(tauguard_collision_bench OBJECT bench/bench_collision.cpp)
  target_compile_options(tauguard_collision_bench PRIVATE ${TAUGUARD_WARNINGS})
  target_compile_definitions(tauguard_collision_bench PRIVATE TAUGUARD_SOURCE_DIR="${TAUGUARD_COLLISION_ROOT}")
  target_link_libraries(tauguard_collision_bench PUBLIC tauguard_collision benchmark::benchmark)

  add_executable(bench_collision $<TARGET_OBJECTS:tauguard_collision_bench>)
  target_link_libraries(bench_collision PRIVATE tauguard_collision benchmark::benchmark benchmark::benchmark_main)
endif()

# The process: the library behind DDS (thin node, written by the services work).
if(TARGET tauguard_collision AND TARGET tauguard_node)
  add_executable(tauguard_collision_server collision_server_node.cpp)
  target_compile_options(tauguard_collision_server PRIVATE ${TAUGUARD_WARNINGS})
  target_link_libraries(tauguard_collision_server PRIVATE tauguard_collision tauguard_node)
endif()

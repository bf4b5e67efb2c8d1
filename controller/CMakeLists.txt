# tauguard_law: the torque law (45) as a pure library (no DDS).
add_library(tauguard_law
  repulsive_potential.cpp
  transition_shaping.cpp
  double_diagonalization.cpp
  reflected_mass.cpp
  null_space_projector.cpp
  classical_projection.cpp
  collision_torque.cpp
  cartesian_impedance.cpp
  joint_limit_avoidance.cpp
  torque_law.cpp
  parameters.cpp)
target_include_directories(tauguard_law PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_law PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_law PUBLIC tauguard_model Eigen3::Eigen PRIVATE yaml-cpp)

# Benchmarks: an OBJECT library (BENCHMARK(...) registrations, no main) for `tauguard bench`,
# and a standalone runner.
add_library(tauguard_law_bench OBJECT bench/bench_law.cpp)
target_compile_options(tauguard_law_bench PRIVATE ${TAUGUARD_WARNINGS})
target_compile_definitions(tauguard_law_bench PRIVATE
  TAUGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TAUGUARD_SHARED_DIR="${TAUGUARD_SHARED_DIR}")
target_link_libraries(tauguard_law_bench PUBLIC tauguard_law benchmark::benchmark)

add_executable(bench_law $<TARGET_OBJECTS:tauguard_law_bench>)
target_link_libraries(bench_law PRIVATE tauguard_law benchmark::benchmark_main)

# What the controller process computes per state (pure), and the process itself.
add_library(tauguard_controller_core controller_core.cpp scene.cpp)
target_include_directories(tauguard_controller_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_controller_core PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_controller_core PUBLIC tauguard_law tauguard_common)
if(TARGET tauguard_node)
  add_executable(tauguard_controller controller_node.cpp)
  target_compile_options(tauguard_controller PRIVATE ${TAUGUARD_WARNINGS})
  target_link_libraries(tauguard_controller PRIVATE tauguard_controller_core tauguard_node)
endif()

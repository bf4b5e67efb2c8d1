# tauguard::law: the torque law (45) as a pure library (no DDS).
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
add_library(tauguard::law ALIAS tauguard_law)
target_include_directories(tauguard_law PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_law PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_law PUBLIC tauguard::model tauguard::config Eigen3::Eigen)

# tauguard::controller_core: what the controller process computes per state (pure, no DDS).
add_library(tauguard_controller_core controller_core.cpp scene.cpp obstacle_fade.cpp)
add_library(tauguard::controller_core ALIAS tauguard_controller_core)
target_include_directories(tauguard_controller_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_controller_core PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_controller_core
  PUBLIC tauguard::law tauguard::collision_model tauguard::common)

# The process: the core behind DDS.
add_executable(tauguard_controller controller_node.cpp)
target_compile_options(tauguard_controller PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_controller PRIVATE tauguard::controller_core tauguard::node
  tauguard::obstacle_messages)

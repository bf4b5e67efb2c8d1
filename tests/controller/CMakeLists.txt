set(_law_tests
  test_repulsive_potential
  test_transition_shaping
  test_double_diagonalization
  test_null_space_projector
  test_collision_torque
  test_torque_law
  test_parameters
  test_projected_links
  test_law_faults)
foreach(t ${_law_tests})
  tauguard_add_test(${t} SOURCES ${t}.cpp LIBS tauguard::law)
endforeach()
# Uses the project's shared allocation counter (tests/support, interposes malloc).
tauguard_add_test(test_no_allocation SOURCES test_no_allocation.cpp LIBS tauguard::law tauguard::test_alloc)
tauguard_add_test(test_controller_core SOURCES test_controller_core.cpp LIBS tauguard::controller_core tauguard::test_alloc)
# Re-evaluation of reported pairs at q_k, reach sizing, the pipelined intake (issue 12 §1).
tauguard_add_test(test_reevaluation SOURCES test_reevaluation.cpp
  LIBS tauguard::controller_core tauguard::collision tauguard::test_alloc)
# The environment class (issue 14 §3): energy with zeta = 0, damping design, fade-out, parameters.
tauguard_add_test(test_environment_law SOURCES test_environment_law.cpp
  LIBS tauguard::controller_core tauguard::collision tauguard::test_alloc)

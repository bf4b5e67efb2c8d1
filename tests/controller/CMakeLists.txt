set(_law_tests
  test_repulsive_potential
  test_transition_shaping
  test_double_diagonalization
  test_null_space_projector
  test_collision_torque
  test_torque_law
  test_parameters
  test_no_allocation)
foreach(t ${_law_tests})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    tauguard_add_test(${t} SOURCES ${t}.cpp LIBS tauguard_law)
  endif()
endforeach()

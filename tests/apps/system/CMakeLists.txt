# Multi-process tests: real executables, real Fast DDS (each test on its own domain id).
tauguard_add_test(test_pipeline SOURCES test_pipeline.cpp
  LIBS tauguard::collision tauguard::controller_core tauguard::bridge tauguard::launch)
foreach(proc sim_bridge robot_bridge collision_server controller udp_sim_peer)
  add_dependencies(test_pipeline tauguard_${proc})
endforeach()
set_tests_properties(test_pipeline PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

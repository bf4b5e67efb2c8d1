# One legitimate writer per control stream (issue 13 §1-2), security off: the real processes
# against an intruder process of their own (tauguard_intruder, a test tool). Domains 160-169.
add_executable(tauguard_intruder intruder_main.cpp)
target_compile_options(tauguard_intruder PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_intruder PRIVATE tauguard::node tauguard::common)
set_target_properties(tauguard_intruder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

tauguard_add_test(test_intake SOURCES test_intake.cpp
  LIBS tauguard::collision tauguard::controller_core tauguard::bridge tauguard::launch)
foreach(proc sim_bridge collision_server controller)
  add_dependencies(test_intake tauguard_${proc})
endforeach()
add_dependencies(test_intake tauguard_intruder)
set_tests_properties(test_intake PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

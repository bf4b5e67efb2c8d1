# Faults in real time: real processes killed with SIGKILL and restarted (domain 225).
tauguard_add_test(test_kill_restart SOURCES test_kill_restart.cpp
  LIBS tauguard::bridge tauguard::launch yaml-cpp)
foreach(proc sim_bridge collision_server controller monitor)
  add_dependencies(test_kill_restart tauguard_${proc})
endforeach()
set_tests_properties(test_kill_restart PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# Law faults reported to every reader: the real processes (domain 230).
tauguard_add_test(test_law_fault_report SOURCES test_law_fault_report.cpp LIBS tauguard::launch tauguard::model)
foreach(proc sim_bridge collision_server controller monitor)
  add_dependencies(test_law_fault_report tauguard_${proc})
endforeach()
set_tests_properties(test_law_fault_report PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

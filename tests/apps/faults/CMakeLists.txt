# Faults in real time: real processes killed with SIGKILL and restarted (domain 225).
tauguard_add_test(test_kill_restart SOURCES test_kill_restart.cpp
  LIBS tauguard::bridge tauguard::launch yaml-cpp)
foreach(proc sim_bridge collision_server controller monitor)
  add_dependencies(test_kill_restart tauguard_${proc})
endforeach()
set_tests_properties(test_kill_restart PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

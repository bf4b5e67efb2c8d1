# Multi-process tests: real executables, real Fast DDS (each test on its own domain id).
tauguard_add_test(test_pipeline SOURCES test_pipeline.cpp
  LIBS tauguard::collision tauguard::controller_core tauguard::bridge tauguard::launch)
foreach(proc sim_bridge robot_bridge collision_server controller udp_sim_peer)
  add_dependencies(test_pipeline tauguard_${proc})
endforeach()
set_tests_properties(test_pipeline PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# Both lockstep forms as processes against the libraries (issue 12 §2): domains 170, 171.
tauguard_add_test(test_lockstep_forms SOURCES test_lockstep_forms.cpp
  LIBS tauguard::collision tauguard::controller_core tauguard::launch)
foreach(proc sim_bridge collision_server controller)
  add_dependencies(test_lockstep_forms tauguard_${proc})
endforeach()
set_tests_properties(test_lockstep_forms PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# Processes that disagree refuse to run (issue 11 §4): domains 226, 227, 229.
tauguard_add_test(test_mismatch SOURCES test_mismatch.cpp LIBS tauguard::launch)
foreach(proc sim_bridge collision_server controller monitor)
  add_dependencies(test_mismatch tauguard_${proc})
endforeach()
set_tests_properties(test_mismatch PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# The launcher with shell processes standing in for the services (apps/launch/launcher.hpp).
tauguard_add_test(test_launcher SOURCES test_launcher.cpp LIBS tauguard::launch)
# The CPU plan (--loop-cpu) of demo, soak and bench latency: pure, no process.
tauguard_add_test(test_cpu_plan SOURCES test_cpu_plan.cpp LIBS tauguard::launch)
add_dependencies(test_launcher tauguard_sim_bridge)  # the wall limit's case runs a real bridge

# The processes' recovery from a discovery that never completes (issue 13 §4): domains 120-122, 172.
tauguard_add_test(test_process_stall_recovery SOURCES test_process_stall_recovery.cpp
  LIBS tauguard::launch)
foreach(proc sim_bridge collision_server controller monitor obstacles)
  add_dependencies(test_process_stall_recovery tauguard_${proc})
endforeach()
set_tests_properties(test_process_stall_recovery PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# Issue 12's real-time test: 10 s of the real processes in real time (domain 123).
tauguard_add_test(test_realtime SOURCES test_realtime.cpp
  LIBS tauguard::controller_core tauguard::launch)
foreach(proc sim_bridge collision_server controller)
  add_dependencies(test_realtime tauguard_${proc})
endforeach()
set_tests_properties(test_realtime PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# Issue 14: multi-process lockstep with an obstacle source, both forms (domains 194, 195).
tauguard_add_test(test_obstacle_lockstep SOURCES test_obstacle_lockstep.cpp
  LIBS tauguard::collision tauguard::controller_core tauguard::launch tauguard::obstacle_messages)
foreach(proc sim_bridge collision_server controller obstacles)
  add_dependencies(test_obstacle_lockstep tauguard_${proc})
endforeach()
set_tests_properties(test_obstacle_lockstep PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# The shipped Panda and YuMi scenes as multi-process lockstep runs (issue 16 §4): domains 207, 208.
tauguard_add_test(test_robot_scenes SOURCES test_robot_scenes.cpp
  LIBS tauguard::collision tauguard::controller_core tauguard::launch)
foreach(proc sim_bridge collision_server controller)
  add_dependencies(test_robot_scenes tauguard_${proc})
endforeach()
set_tests_properties(test_robot_scenes PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

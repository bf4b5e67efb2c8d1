tauguard_add_test(test_inspect_model SHARED_ROBOTS SOURCES test_inspect_model.cpp LIBS tauguard::model yaml-cpp GTest::gmock)
add_dependencies(test_inspect_model tauguard)
tauguard_add_test(test_inspect_distances SHARED_ROBOTS SOURCES test_inspect_distances.cpp LIBS tauguard::cli)
tauguard_add_test(test_documented_figures SOURCES test_documented_figures.cpp LIBS tauguard::cli yaml-cpp)
tauguard_add_test(test_run_record SOURCES test_run_record.cpp LIBS tauguard::launch)
# The commands' outputs and exit codes as a user sees them: the real tauguard binary (and, for
# the demo and soak, the processes it starts).
tauguard_add_test(test_cli_outputs SOURCES test_cli_outputs.cpp LIBS yaml-cpp tauguard::test_support)
add_dependencies(test_cli_outputs tauguard)
# Serial: its demo and soak run the processes in real time and assert the cycles a 1 kHz loop
# makes; beside the benchmarks (ctest -j2) one run made 426 of 2000 cycles.
set_tests_properties(test_cli_outputs PROPERTIES RUN_SERIAL TRUE)
tauguard_add_test(test_fit_validate SHARED_ROBOTS SOURCES test_fit_validate.cpp LIBS tauguard::cli)
# The obstacle demo and the monitor's obstacle rows (issue 14): the real tauguard binary and the
# processes it starts, DDS domains 190-193.
tauguard_add_test(test_obstacle_demo SOURCES test_obstacle_demo.cpp LIBS tauguard::node yaml-cpp)
add_dependencies(test_obstacle_demo tauguard)
# Serial: the demo runs six processes in real time, secured (its default), and what it asserts
# (the arm yields, never touches, the task recovers) needs the 1 kHz loop it is made for. Beside
# another heavy test (ctest -j2) one CI-like run reached 51 cycles a second and the demo's own
# wall-time bound (duration + 60 s) ended it.
set_tests_properties(test_obstacle_demo PROPERTIES RUN_SERIAL TRUE)

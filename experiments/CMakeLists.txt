# The paper's experiments (issue 6): `tauguard experiment <name>`, as a library so that the
# tests in tests/experiments run exactly the code the command runs.
# run_record.cpp (CSV writer, gnuplot runner) is compiled into this library from its one
# source in services/cli, not copied.
if(TARGET tauguard_pipeline)
  add_library(tauguard_experiments
    experiment_command.cpp
    experiment_common.cpp
    fig8.cpp
    planar3.cpp
    humanoid.cpp
    exp23.cpp
    system_run.cpp
    ${CMAKE_SOURCE_DIR}/services/cli/run_record.cpp)
  target_include_directories(tauguard_experiments PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_options(tauguard_experiments PRIVATE ${TAUGUARD_WARNINGS})
  target_link_libraries(tauguard_experiments PUBLIC tauguard_pipeline tauguard_law tauguard_model tauguard_mujoco tauguard_common tauguard_node)
endif()

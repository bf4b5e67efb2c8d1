# What composes the components (DESIGN §6): the in-process pipeline, the launcher and recorder
# of the processes, the paper's experiments, the benchmark mains and the `tauguard` command.
# Nothing below apps/ includes anything from here.

# The whole system in one process (demo --inproc, experiments, the multi-process tests' reference).
add_library(tauguard_pipeline pipeline/inproc_pipeline.cpp)
add_library(tauguard::pipeline ALIAS tauguard_pipeline)
target_include_directories(tauguard_pipeline PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_pipeline PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_pipeline PUBLIC tauguard::collision tauguard::controller_core tauguard::bridge
  tauguard::obstacle_scene)

# Starting the processes and recording what they publish; run records (CSV, plots).
add_library(tauguard_launch launch/launcher.cpp launch/system_recorder.cpp launch/run_record.cpp
  launch/security_setup.cpp launch/cpu_plan.cpp)
add_library(tauguard::launch ALIAS tauguard_launch)
target_include_directories(tauguard_launch PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_launch PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_launch PUBLIC tauguard::pipeline tauguard::node tauguard::common
  tauguard::obstacle_messages)

# The paper's experiments, as a library so that tests run exactly the code the command runs.
add_library(tauguard_experiments
  experiments/experiment_command.cpp
  experiments/experiment_common.cpp
  experiments/fig8.cpp
  experiments/planar3.cpp
  experiments/humanoid.cpp
  experiments/exp23.cpp
  experiments/system_run.cpp
  experiments/lockstep_forms.cpp)
add_library(tauguard::experiments ALIAS tauguard_experiments)
target_include_directories(tauguard_experiments PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_experiments PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_experiments PUBLIC tauguard::launch tauguard::law tauguard::model tauguard::mujoco tauguard::common)

# Benchmarks: OBJECT libraries (BENCHMARK(...) registrations, no main) linked into
# `tauguard bench`, and a standalone runner for each.
set(_bench_defs TAUGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TAUGUARD_SHARED_DIR="${TAUGUARD_SHARED_DIR}")
foreach(bench model collision law)
  add_library(tauguard_${bench}_bench OBJECT bench/bench_${bench}.cpp)
  add_library(tauguard::${bench}_bench ALIAS tauguard_${bench}_bench)
  target_compile_options(tauguard_${bench}_bench PRIVATE ${TAUGUARD_WARNINGS})
  target_compile_definitions(tauguard_${bench}_bench PRIVATE ${_bench_defs})
  target_link_libraries(tauguard_${bench}_bench PUBLIC benchmark::benchmark tauguard::common)
  add_executable(bench_${bench} $<TARGET_OBJECTS:tauguard_${bench}_bench>)
  target_link_libraries(bench_${bench} PRIVATE tauguard::${bench}_bench benchmark::benchmark_main)
endforeach()
target_link_libraries(tauguard_model_bench PUBLIC tauguard::model tauguard::mujoco)
target_link_libraries(tauguard_collision_bench PUBLIC tauguard::collision)
target_link_libraries(tauguard_law_bench PUBLIC tauguard::law tauguard::controller_core tauguard::collision_model)

# The latency benchmark's pure parts (ping cycles, blocks, ratios) and its transport baselines
# (Fast DDS and bare UDP ping-pong).
add_library(tauguard_round_trip bench/round_trip.cpp)
add_library(tauguard::round_trip ALIAS tauguard_round_trip)
target_include_directories(tauguard_round_trip PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_round_trip PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_round_trip PUBLIC tauguard::latency)
add_executable(tauguard_pingpong bench/pingpong_main.cpp)
target_compile_options(tauguard_pingpong PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_pingpong PRIVATE tauguard::round_trip tauguard::node)

# MCAP record/replay (tauguard record, replay, target) and the topic tap of the viewer.
add_subdirectory(record)
# The live viewer: Foxglove WebSocket protocol and the built-in page (web/).
if(TAUGUARD_WEB)
  add_subdirectory(viz)
endif()

# The tauguard command-line front end: its commands as a library (tests call them), and main.
add_library(tauguard_cli
  cli/inspect_model.cpp
  cli/inspect_distances.cpp
  cli/bench_command.cpp
  cli/bench_latency.cpp
  cli/bench_recording.cpp
  cli/demo_command.cpp
  cli/soak_command.cpp
  cli/fit_command.cpp
  cli/validate_command.cpp)
add_library(tauguard::cli ALIAS tauguard_cli)
target_include_directories(tauguard_cli PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_cli PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_cli PUBLIC
  tauguard::experiments tauguard::launch tauguard::pipeline tauguard::collision tauguard::model
  tauguard::round_trip tauguard::node tauguard::common tauguard::fit tauguard::record
  benchmark::benchmark yaml-cpp)
add_executable(tauguard cli/main.cpp)
target_compile_options(tauguard PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard PRIVATE tauguard::cli
  tauguard::model_bench tauguard::collision_bench tauguard::law_bench)
# The processes tauguard starts (demo, run): built with it.
add_dependencies(tauguard tauguard_sim_bridge tauguard_robot_bridge tauguard_collision_server
  tauguard_controller tauguard_monitor tauguard_udp_sim_peer tauguard_pingpong)
if(TAUGUARD_WEB)
  add_dependencies(tauguard tauguard_viz tauguard_viz_client)
endif()

# The scripted obstacle source (issue 14): `tauguard obstacles --scene FILE`.
add_library(tauguard_obstacle_scene obstacles/obstacle_scene.cpp)
add_library(tauguard::obstacle_scene ALIAS tauguard_obstacle_scene)
target_include_directories(tauguard_obstacle_scene PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_obstacle_scene PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_obstacle_scene PUBLIC tauguard::collision_geometry tauguard::config)
add_executable(tauguard_obstacles obstacles/obstacles_main.cpp)
target_compile_options(tauguard_obstacles PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_obstacles PRIVATE tauguard::obstacle_scene tauguard::obstacle_messages
  tauguard::node)
add_dependencies(tauguard tauguard_obstacles)

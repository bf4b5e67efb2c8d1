add_library(tauguard_model
  model.cpp
  urdf_loader.cpp
  kinematics.cpp
  dynamics.cpp)
target_include_directories(tauguard_model PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_model PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_model
  PUBLIC Eigen3::Eigen
  PRIVATE ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
target_include_directories(tauguard_model PRIVATE ${urdfdom_INCLUDE_DIRS})

# Benchmarks: an OBJECT library linked into `tauguard bench`, and a standalone binary.
add_library(tauguard_model_bench OBJECT bench/bench_model.cpp)
target_compile_options(tauguard_model_bench PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_model_bench PUBLIC tauguard_model tauguard_mujoco tauguard_common benchmark::benchmark)
add_executable(bench_model bench/bench_model.cpp)
target_link_libraries(bench_model PRIVATE tauguard_model tauguard_mujoco tauguard_common benchmark::benchmark_main)

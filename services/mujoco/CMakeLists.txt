# The URDF in MuJoCo with matched conventions: one place for the sim bridge, the model's
# cross-check test and the model benchmark.
add_library(tauguard_mujoco mujoco_urdf.cpp)
add_library(tauguard::mujoco ALIAS tauguard_mujoco)
target_include_directories(tauguard_mujoco PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_mujoco PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_mujoco PUBLIC mujoco::mujoco PRIVATE tinyxml2::tinyxml2 Eigen3::Eigen)

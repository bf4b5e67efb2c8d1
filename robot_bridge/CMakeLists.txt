# MuJoCo side of the bridges: the URDF in MuJoCo with matched conventions.
add_library(tauguard_mujoco mujoco_urdf.cpp)
target_include_directories(tauguard_mujoco PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_mujoco PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_mujoco PUBLIC mujoco::mujoco PRIVATE tinyxml2::tinyxml2 Eigen3::Eigen)

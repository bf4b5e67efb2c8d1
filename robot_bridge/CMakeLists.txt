# MuJoCo side of the bridges: the URDF in MuJoCo with matched conventions.
add_library(tauguard_mujoco mujoco_urdf.cpp)
target_include_directories(tauguard_mujoco PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_mujoco PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_mujoco PUBLIC mujoco::mujoco PRIVATE tinyxml2::tinyxml2 Eigen3::Eigen)

# The bridge core (no DDS) and the hardware backends.
add_library(tauguard_bridge bridge_core.cpp mujoco_robot.cpp)
target_include_directories(tauguard_bridge PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_bridge PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_bridge PUBLIC tauguard_model tauguard_mujoco tauguard_common)

add_executable(tauguard_sim_bridge sim_bridge_node.cpp)
target_compile_options(tauguard_sim_bridge PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_sim_bridge PRIVATE tauguard_bridge tauguard_node)

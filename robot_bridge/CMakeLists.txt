# The bridge core (no DDS) and the hardware backends (MuJoCo, UDP).
add_library(tauguard_bridge bridge_core.cpp mujoco_robot.cpp udp_protocol.cpp udp_robot.cpp)
add_library(tauguard::bridge ALIAS tauguard_bridge)
target_include_directories(tauguard_bridge PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_bridge PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_bridge PUBLIC tauguard::model tauguard::mujoco tauguard::common tauguard::config tauguard::latency)

# The DDS side shared by both bridges, and the two processes.
add_library(tauguard_bridge_node bridge_node.cpp)
add_library(tauguard::bridge_node ALIAS tauguard_bridge_node)
target_compile_options(tauguard_bridge_node PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_bridge_node PUBLIC tauguard::bridge tauguard::node)
foreach(proc sim_bridge robot_bridge)
  add_executable(tauguard_${proc} ${proc}_node.cpp)
  target_compile_options(tauguard_${proc} PRIVATE ${TAUGUARD_WARNINGS})
  target_link_libraries(tauguard_${proc} PRIVATE tauguard::bridge_node)
endforeach()

# A MuJoCo robot on the robot's side of the UDP protocol (tests, demos).
add_executable(tauguard_udp_sim_peer udp_sim_peer.cpp)
target_compile_options(tauguard_udp_sim_peer PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_udp_sim_peer PRIVATE tauguard::bridge tauguard::node)

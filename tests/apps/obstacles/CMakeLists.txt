# The scripted obstacle source (issue 14 §4).
tauguard_add_test(test_obstacle_scene SOURCES test_obstacle_scene.cpp
  LIBS tauguard::obstacle_scene tauguard::obstacle_messages)
add_dependencies(test_obstacle_scene tauguard_obstacles)

tauguard_add_test(test_ssv_distance
  SOURCES test_ssv_distance.cpp
  LIBS tauguard::collision_geometry)
tauguard_add_test(test_collision_model SHARED_ROBOTS
  SOURCES test_collision_model.cpp
  LIBS tauguard::collision yaml-cpp)
tauguard_add_test(test_collision_identity
  SOURCES test_collision_identity.cpp
  LIBS tauguard::collision_model tauguard::node)

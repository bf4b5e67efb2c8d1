tauguard_add_test(test_ssv_distance
  SOURCES geometry/test_ssv_distance.cpp
  LIBS tauguard::collision_geometry)
tauguard_add_test(test_collision_model SHARED_ROBOTS
  SOURCES test_collision_model.cpp
  LIBS tauguard::collision yaml-cpp)
tauguard_add_test(test_distance_query SHARED_ROBOTS
  SOURCES test_distance_query.cpp
  LIBS tauguard::collision tauguard::test_alloc)
tauguard_add_test(test_collision_identity
  SOURCES test_collision_identity.cpp
  LIBS tauguard::collision tauguard::node)

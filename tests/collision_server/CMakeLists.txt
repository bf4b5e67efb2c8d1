tauguard_add_test(test_distance_query SHARED_ROBOTS
  SOURCES test_distance_query.cpp
  LIBS tauguard::collision tauguard::test_alloc)
tauguard_add_test(test_volume_reach SOURCES test_volume_reach.cpp LIBS tauguard::collision)

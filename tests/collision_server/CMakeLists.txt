tauguard_add_test(test_distance_query SHARED_ROBOTS
  SOURCES test_distance_query.cpp
  LIBS tauguard::collision tauguard::test_alloc)

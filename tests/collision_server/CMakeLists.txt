tauguard_add_test(test_distance_query SHARED_ROBOTS
  SOURCES test_distance_query.cpp
  LIBS tauguard::collision tauguard::test_alloc)
tauguard_add_test(test_volume_reach SOURCES test_volume_reach.cpp LIBS tauguard::collision)
# Robot-obstacle pairs (issue 14): against FCL, brute force, finite differences, expiry.
tauguard_add_test(test_environment_query
  SOURCES test_environment_query.cpp
  LIBS tauguard::collision tauguard::test_alloc fcl)

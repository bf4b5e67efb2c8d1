tauguard_add_test(test_ssv_distance
  SOURCES geometry/test_ssv_distance.cpp
  LIBS tauguard_collision_geometry)

if(TARGET tauguard_collision)
  tauguard_add_test(test_collision_model
    SOURCES test_collision_model.cpp
    LIBS tauguard_collision yaml-cpp)
  tauguard_add_test(test_distance_query
    SOURCES test_distance_query.cpp
    LIBS tauguard_collision tauguard_test_alloc)
  tauguard_add_test(test_inspect_distances
    SOURCES test_inspect_distances.cpp
    LIBS tauguard_collision)
endif()

# Collision distance engine (pure libraries, no DDS): volumes and closed-form distances
# (tauguard::collision_geometry), the collision model and the distance query (tauguard::collision).
add_library(tauguard_collision_geometry
  geometry/ssv_distance.cpp
  geometry/volume.cpp)
add_library(tauguard::collision_geometry ALIAS tauguard_collision_geometry)
target_include_directories(tauguard_collision_geometry PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_collision_geometry PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_collision_geometry PUBLIC Eigen3::Eigen fcl)

add_library(tauguard_collision
  collision_model.cpp
  distance_query.cpp)
add_library(tauguard::collision ALIAS tauguard_collision)
target_include_directories(tauguard_collision PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_collision PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_collision
  PUBLIC tauguard::collision_geometry tauguard::model tauguard::config Eigen3::Eigen fcl
  PRIVATE tinyxml2::tinyxml2)
target_compile_definitions(tauguard_collision PRIVATE TAUGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The process: the library behind DDS.
add_executable(tauguard_collision_server collision_server_node.cpp)
target_compile_options(tauguard_collision_server PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_collision_server PRIVATE tauguard::collision tauguard::node)

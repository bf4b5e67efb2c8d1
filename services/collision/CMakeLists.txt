# The collision model, shared by the collision server (culling, query) and the controller
# (re-evaluating reported pairs at the current state): volumes and their closed-form distances
# (tauguard::collision_geometry), the model read from YAML / URDF with its identity
# (tauguard::collision_model). Pure libraries, no DDS.
add_library(tauguard_collision_geometry
  geometry/ssv_distance.cpp
  geometry/volume.cpp
  obstacles.cpp)
add_library(tauguard::collision_geometry ALIAS tauguard_collision_geometry)
target_include_directories(tauguard_collision_geometry PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_collision_geometry PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_collision_geometry PUBLIC Eigen3::Eigen fcl)

add_library(tauguard_collision_model collision_model.cpp pair_geometry.cpp)
add_library(tauguard::collision_model ALIAS tauguard_collision_model)
target_include_directories(tauguard_collision_model PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_collision_model PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_collision_model
  PUBLIC tauguard::collision_geometry tauguard::model tauguard::config Eigen3::Eigen fcl
  PRIVATE tinyxml2::tinyxml2)
target_compile_definitions(tauguard_collision_model PRIVATE TAUGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

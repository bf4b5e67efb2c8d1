add_library(tauguard_model
  model.cpp
  urdf_loader.cpp
  urdf_numbers.cpp
  kinematics.cpp
  dynamics.cpp
  state_plausibility.cpp)
add_library(tauguard::model ALIAS tauguard_model)
target_include_directories(tauguard_model PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_model PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_model
  PUBLIC Eigen3::Eigen
  PRIVATE ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
target_include_directories(tauguard_model PRIVATE ${urdfdom_INCLUDE_DIRS})

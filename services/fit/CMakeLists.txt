# tauguard::fit: collision volumes fitted to a URDF's meshes (assimp, qhull) and the pair matrix
# (adjacent / always / never colliding link pairs, SRDF). Pure library, no DDS.
find_package(assimp REQUIRED)
find_library(TAUGUARD_QHULL_R qhull_r REQUIRED)
add_library(tauguard_fit mesh.cpp volume_fit.cpp robot_fit.cpp pair_matrix.cpp)
add_library(tauguard::fit ALIAS tauguard_fit)
target_include_directories(tauguard_fit PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_fit PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_fit
  PUBLIC tauguard::model tauguard::config Eigen3::Eigen
  PRIVATE assimp::assimp ${TAUGUARD_QHULL_R} tinyxml2::tinyxml2)

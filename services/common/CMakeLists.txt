# Header-only helpers shared by every process and the CLI.
add_library(tauguard_common INTERFACE)
add_library(tauguard::common ALIAS tauguard_common)
target_include_directories(tauguard_common INTERFACE ${CMAKE_SOURCE_DIR})
target_compile_definitions(tauguard_common INTERFACE TAUGUARD_CONFIG_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/config")
target_link_libraries(tauguard_common INTERFACE Eigen3::Eigen)

# Tests mirror the source tree. Each test folder has its own CMakeLists.txt.
# Helper: tauguard_add_test(name SOURCES... LIBS...) builds a GoogleTest binary and registers it with ctest.
function(tauguard_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${TAUGUARD_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    TAUGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TAUGUARD_SHARED_DIR="${TAUGUARD_SHARED_DIR}"
    TAUGUARD_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

add_subdirectory(support)

add_subdirectory(services)
add_subdirectory(controller)
add_subdirectory(collision_server)
add_subdirectory(robot_bridge)
add_subdirectory(apps)
add_subdirectory(fuzz)
add_subdirectory(layering)

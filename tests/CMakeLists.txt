# Tests mirror the source tree. Each test folder has its own CMakeLists.txt.
# Helper: tauguard_add_test(name [SHARED_ROBOTS] SOURCES... LIBS...) builds a GoogleTest binary and
# registers it with ctest. SHARED_ROBOTS: it uses third-party robots of ../shared/robots, whose
# cases skip (GTEST_SKIP, one line saying why) in a clone without them; each case is then its
# own ctest test (<name>.<case>), so ctest counts the skipped ones.
include(GoogleTest)
# The commands run with DDS Security by default and generate credentials on first use into the
# user's folder (docs/security.md): the tests' commands use a folder of the build tree instead
# (every tauguard_add_test test gets TAUGUARD_SECURITY_HOME; tests added otherwise that
# run commands add it themselves, as tests/apps/viz does), never the home of whoever runs ctest.
set(TAUGUARD_TEST_SECURITY_HOME "${CMAKE_BINARY_DIR}/test-security-home")

function(tauguard_add_test name)
  cmake_parse_arguments(T "SHARED_ROBOTS" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${TAUGUARD_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    TAUGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TAUGUARD_SHARED_DIR="${TAUGUARD_SHARED_DIR}"
    TAUGUARD_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(T_SHARED_ROBOTS)
    gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_MODE PRE_TEST
      PROPERTIES ENVIRONMENT "TAUGUARD_SECURITY_HOME=${TAUGUARD_TEST_SECURITY_HOME}")
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT
      "TAUGUARD_SECURITY_HOME=${TAUGUARD_TEST_SECURITY_HOME}")
  endif()
endfunction()

add_subdirectory(support)

add_subdirectory(services)
add_subdirectory(controller)
add_subdirectory(collision_server)
add_subdirectory(robot_bridge)
add_subdirectory(apps)
add_subdirectory(fuzz)
add_subdirectory(layering)


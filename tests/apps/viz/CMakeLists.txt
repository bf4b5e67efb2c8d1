# The viewer and the recordings, tested with the reference JavaScript libraries (web/package.json,
# installed by scripts/bootstrap.sh with npm ci). DDS domains 140-149.
find_program(NODE node REQUIRED)
set(_viz_env "NODE_PATH=${CMAKE_SOURCE_DIR}/web/node_modules"
  "TAUGUARD_SECURITY_HOME=${TAUGUARD_TEST_SECURITY_HOME}")
set(_viz_work ${CMAKE_BINARY_DIR}/tests/viz)
file(MAKE_DIRECTORY ${_viz_work})
add_test(NAME test_viz_demo_mcap
  COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_mcap.js $<TARGET_FILE:tauguard>
          ${_viz_work} 140 144)
set_tests_properties(test_viz_demo_mcap PROPERTIES ENVIRONMENT "${_viz_env}" TIMEOUT 900)
add_test(NAME test_viz_live
  COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test_viz_live.js ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR} ${_viz_work})
set_tests_properties(test_viz_live PROPERTIES ENVIRONMENT "${_viz_env}" TIMEOUT 900)
add_test(NAME test_viz_page
  COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test_viz_page.js ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR} ${_viz_work})
set_tests_properties(test_viz_page PROPERTIES ENVIRONMENT "${_viz_env}" TIMEOUT 900)
add_test(NAME test_target
  COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test_target.js ${CMAKE_BINARY_DIR} ${_viz_work})
set_tests_properties(test_target PROPERTIES ENVIRONMENT "${_viz_env}" TIMEOUT 600)
# Issue 15: a recording replayed into the monitor gives the live run's per-second table
# (DDS domains 145 and 146).
add_test(NAME test_replay_monitor
  COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test_replay_monitor.js ${CMAKE_BINARY_DIR}
          ${_viz_work} 145)
set_tests_properties(test_replay_monitor PROPERTIES ENVIRONMENT "${_viz_env}" TIMEOUT 900)

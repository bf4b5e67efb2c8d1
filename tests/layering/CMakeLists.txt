# Imports run one way (DESIGN §6): a test, so that an upward include fails CI.
add_test(NAME layering COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_layering.sh ${CMAKE_SOURCE_DIR})

# tauguard_viz: the Foxglove WebSocket bridge and the built-in page's server (docs/viz.md).
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_program(NODE node REQUIRED)
# Foxglove's JSON schemas from the npm package (web/package-lock.json), into the build.
set(_schemas_cpp ${CMAKE_CURRENT_BINARY_DIR}/foxglove_schemas.cpp)
add_custom_command(
  OUTPUT ${_schemas_cpp}
  COMMAND ${NODE} ${CMAKE_SOURCE_DIR}/web/tools/export_schemas.js ${_schemas_cpp}
  DEPENDS ${CMAKE_SOURCE_DIR}/web/tools/export_schemas.js ${CMAKE_SOURCE_DIR}/web/package-lock.json
  COMMENT "Foxglove JSON schemas (@foxglove/schemas)"
  VERBATIM)
# The protocol server alone, in C++17: websocketpp 0.8.2's headers are not valid C++20
# (template-ids on constructors and destructors).
add_library(tauguard_foxglove_server foxglove_server.cpp)
add_library(tauguard::foxglove_server ALIAS tauguard_foxglove_server)
set_target_properties(tauguard_foxglove_server PROPERTIES CXX_STANDARD 17)
target_include_directories(tauguard_foxglove_server PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_foxglove_server PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_foxglove_server PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog
  PUBLIC Threads::Threads)
add_library(tauguard_viz_lib scene_builder.cpp ${_schemas_cpp})
add_library(tauguard::viz ALIAS tauguard_viz_lib)
target_include_directories(tauguard_viz_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_viz_lib PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_viz_lib PUBLIC tauguard::foxglove_server tauguard::collision_model tauguard::model
  nlohmann_json::nlohmann_json spdlog::spdlog)
add_executable(tauguard_viz viz_main.cpp)
target_compile_options(tauguard_viz PRIVATE ${TAUGUARD_WARNINGS})
target_compile_definitions(tauguard_viz PRIVATE TAUGUARD_WEB_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/web")
target_link_libraries(tauguard_viz PRIVATE tauguard::viz tauguard::record tauguard::node
  tauguard::obstacle_messages)
# A headless client (bench latency --compare-viz's viewer), C++17 for websocketpp.
add_executable(tauguard_viz_client viz_client_main.cpp)
set_target_properties(tauguard_viz_client PROPERTIES CXX_STANDARD 17)
target_compile_options(tauguard_viz_client PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_viz_client PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(tauguard_viz_client PRIVATE ${CMAKE_SOURCE_DIR})

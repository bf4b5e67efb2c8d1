cmake_minimum_required(VERSION 3.25)
project(tauguard VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Warnings on for our own code (generated code gets its own flags where it is built).
set(TAUGUARD_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# Where the third-party robot descriptions live: ../shared/robots beside the checkout.
set(TAUGUARD_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "the shared/ folder (robots, paper)")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fcl REQUIRED)
find_package(mujoco REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(fastcdr REQUIRED)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The viewer (apps/viz) and its tests need web/ installed (node, web/node_modules: the Foxglove
# schemas are generated from it). OFF for a build of the processes only, as the images' build
# stage does (scripts/build.sh passes it with TAUGUARD_NO_WEB=1, docs/containers.md).
option(TAUGUARD_WEB "build tauguard_viz and the tests that need web/ (node, web/node_modules)" ON)
if(NOT TAUGUARD_WEB)
  message(STATUS "tauguard: TAUGUARD_WEB off: tauguard_viz and the web/ tests are not built")
endif()

enable_testing()

# Imports run one way (DESIGN §6): services/ (the ground) <- controller/, collision_server/,
# robot_bridge/ (each a pure library and a thin node) <- apps/ (what composes them). Every
# target has an ALIAS tauguard::<name>, and targets are linked by that name only, so a missing
# component is a configure error, never a link error.
add_subdirectory(idl)
add_subdirectory(services)
add_subdirectory(controller)
add_subdirectory(collision_server)
add_subdirectory(robot_bridge)
add_subdirectory(apps)
add_subdirectory(tests)

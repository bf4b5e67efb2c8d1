# libFuzzer targets (ASan + UBSan) for tauguard's loaders and incoming-message validation.
#
# A project of its own, configured by scripts/fuzz.sh into build-fuzz/ with clang:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
# It compiles only the tauguard sources the targets need, with the sanitizer flags (so the
# code under test is instrumented for coverage and checked), against the Debian libraries
# (urdfdom, yaml-cpp, tinyxml2, FCL: not instrumented; ASan still checks every access our
# code makes to their memory). No Fast DDS, no MuJoCo: the fuzz build stays small.
cmake_minimum_required(VERSION 3.25)
project(tauguard_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g")

get_filename_component(TAUGUARD_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fcl REQUIRED)

# UBSan findings abort (-fno-sanitize-recover) so that libFuzzer keeps them as crashes.
set(TAUGUARD_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(TAUGUARD_FUZZ_WARNINGS -Wall -Wextra -Wno-unused-parameter)

# The code under test: coverage-instrumented (fuzzer-no-link), sanitized.
function(tauguard_fuzz_library name)
  cmake_parse_arguments(L "" "" "SOURCES;LIBS" ${ARGN})
  list(TRANSFORM L_SOURCES PREPEND "${TAUGUARD_ROOT}/")
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC ${TAUGUARD_ROOT})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link ${TAUGUARD_FUZZ_SANITIZE} ${TAUGUARD_FUZZ_WARNINGS})
  target_compile_definitions(${name} PRIVATE TAUGUARD_SOURCE_DIR="${TAUGUARD_ROOT}")
  target_link_libraries(${name} PUBLIC ${L_LIBS})
endfunction()

tauguard_fuzz_library(fz_model
  SOURCES services/model/model.cpp services/model/urdf_loader.cpp services/model/urdf_numbers.cpp services/model/kinematics.cpp services/model/dynamics.cpp
  LIBS Eigen3::Eigen ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
target_include_directories(fz_model PRIVATE ${urdfdom_INCLUDE_DIRS})

# The one config reader (services/config) under every YAML loader.
tauguard_fuzz_library(fz_config
  SOURCES services/config/config_reader.cpp
  LIBS Eigen3::Eigen yaml-cpp)

tauguard_fuzz_library(fz_collision
  SOURCES services/collision/collision_model.cpp services/collision/geometry/volume.cpp services/collision/geometry/ssv_distance.cpp
  LIBS fz_model fz_config fcl tinyxml2::tinyxml2)

tauguard_fuzz_library(fz_params
  SOURCES controller/parameters.cpp controller/transition_shaping.cpp controller/repulsive_potential.cpp
  LIBS fz_model fz_config)

tauguard_fuzz_library(fz_bridge
  SOURCES robot_bridge/bridge_core.cpp robot_bridge/udp_protocol.cpp
          services/latency/watchdog_runs.cpp
  LIBS fz_model fz_config)

# The targets: name -> library.
set(TAUGUARD_FUZZ_TARGETS "")
function(tauguard_fuzz_target name lib)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${lib})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${TAUGUARD_FUZZ_SANITIZE} ${TAUGUARD_FUZZ_WARNINGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${TAUGUARD_FUZZ_SANITIZE})
  target_compile_definitions(${name} PRIVATE TAUGUARD_SOURCE_DIR="${TAUGUARD_ROOT}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

tauguard_fuzz_target(fuzz_urdf fz_model)
tauguard_fuzz_target(fuzz_collision_model fz_collision)
tauguard_fuzz_target(fuzz_controller_params fz_params)
tauguard_fuzz_target(fuzz_bridge_config fz_bridge)
tauguard_fuzz_target(fuzz_bridge_command fz_bridge)
tauguard_fuzz_target(fuzz_udp_decode fz_bridge)

# Writes the binary seeds (UDP datagrams from the real encoders, bridge command programs).
add_executable(fuzz_make_seeds make_seeds.cpp ${TAUGUARD_ROOT}/robot_bridge/udp_protocol.cpp)
target_include_directories(fuzz_make_seeds PRIVATE ${TAUGUARD_ROOT})
target_compile_options(fuzz_make_seeds PRIVATE ${TAUGUARD_FUZZ_WARNINGS})

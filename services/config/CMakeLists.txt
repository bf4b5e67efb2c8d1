# tauguard::config: the one strict YAML reader of every configuration file (ConfigError:
# file, line, field, reason). Used by the controller parameters and scenes, the bridge config
# and the collision model.
add_library(tauguard_config config_reader.cpp)
add_library(tauguard::config ALIAS tauguard_config)
target_include_directories(tauguard_config PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_config PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_config PUBLIC yaml-cpp Eigen3::Eigen)

# Every YAML file of the repository loads with its loader (and the ones meant to be rejected are).
tauguard_add_test(test_config_files SOURCES test_config_files.cpp
  LIBS tauguard::config tauguard::law tauguard::controller_core tauguard::bridge tauguard::collision
    tauguard::obstacle_scene)

# The system without DDS (demo --inproc, experiments, the reference for multi-process tests).
if(TARGET tauguard_collision AND TARGET tauguard_controller_core AND TARGET tauguard_bridge)
  add_library(tauguard_pipeline inproc_pipeline.cpp)
  target_include_directories(tauguard_pipeline PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_options(tauguard_pipeline PRIVATE ${TAUGUARD_WARNINGS})
  target_link_libraries(tauguard_pipeline PUBLIC tauguard_collision tauguard_controller_core tauguard_bridge)
endif()

# The tauguard command-line front end. Included last from the top level, so that it can link
# the commands and benchmarks of every component that is built.
add_executable(tauguard main.cpp inspect_model.cpp bench_command.cpp demo_command.cpp)
target_compile_options(tauguard PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard PRIVATE tauguard_model tauguard_common tauguard_model_bench benchmark::benchmark)
if(TARGET tauguard_collision)
  target_compile_definitions(tauguard PRIVATE TAUGUARD_HAVE_COLLISION)
  target_link_libraries(tauguard PRIVATE tauguard_collision)
endif()
foreach(bench tauguard_collision_bench tauguard_law_bench)
  if(TARGET ${bench})
    target_link_libraries(tauguard PRIVATE ${bench})
  endif()
endforeach()

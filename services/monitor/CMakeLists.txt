add_executable(tauguard_monitor monitor_main.cpp)
target_compile_options(tauguard_monitor PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_monitor PRIVATE tauguard::node)

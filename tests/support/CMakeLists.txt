# Test-only support: allocation counter (interposes malloc in the test binary).
add_library(tauguard_test_alloc STATIC alloc_counter.cpp)
add_library(tauguard::test_alloc ALIAS tauguard_test_alloc)
target_include_directories(tauguard_test_alloc PUBLIC ${CMAKE_SOURCE_DIR})
# Header-only helpers (tauguard_command.hpp: the real tauguard binary as a user runs it).
add_library(tauguard_test_support INTERFACE)
add_library(tauguard::test_support ALIAS tauguard_test_support)
target_include_directories(tauguard_test_support INTERFACE ${CMAKE_SOURCE_DIR})

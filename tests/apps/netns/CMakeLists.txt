# The services on separate hosts: each process in its own Linux network namespace (root, ip and
# nft needed; skipped without root), UDP only, with packet loss and an outage from nftables.
tauguard_add_test(test_netns SOURCES test_netns.cpp
  LIBS tauguard::collision tauguard::controller_core tauguard::bridge tauguard::launch yaml-cpp)
target_include_directories(test_netns PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
foreach(proc sim_bridge collision_server controller monitor)
  add_dependencies(test_netns tauguard_${proc})
endforeach()
set_tests_properties(test_netns PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

tauguard_add_test(test_bridge_core SHARED_ROBOTS SOURCES test_bridge_core.cpp LIBS tauguard::bridge tauguard::test_alloc)

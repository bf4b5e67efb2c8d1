tauguard_add_test(test_stall_recovery SOURCES test_stall_recovery.cpp LIBS tauguard::dds)

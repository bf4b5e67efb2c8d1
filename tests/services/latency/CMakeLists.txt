tauguard_add_test(test_gap_deadline SOURCES test_gap_deadline.cpp LIBS tauguard::latency)

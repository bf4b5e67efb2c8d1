tauguard_add_test(test_identity SOURCES test_identity.cpp LIBS tauguard::node tauguard::model)
tauguard_add_test(test_transition_log SOURCES test_transition_log.cpp LIBS tauguard::node tauguard::test_alloc)

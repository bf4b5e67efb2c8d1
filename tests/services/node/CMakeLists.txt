tauguard_add_test(test_identity SOURCES test_identity.cpp LIBS tauguard::node tauguard::model)

tauguard_add_test(test_volume_fit SOURCES test_volume_fit.cpp LIBS tauguard::fit)
tauguard_add_test(test_pair_matrix SOURCES test_pair_matrix.cpp LIBS tauguard::fit tauguard::model)

# The canonical form of recorded and viewed samples (apps/record/canonical.hpp).
tauguard_add_test(test_canonical SOURCES test_canonical.cpp LIBS tauguard::record)

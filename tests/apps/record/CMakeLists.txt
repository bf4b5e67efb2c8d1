# The canonical form of recorded and viewed samples (apps/record/canonical.hpp) and the rate cap
# of the viewer and the recorder (apps/record/rate_cap.hpp).
tauguard_add_test(test_canonical SOURCES test_canonical.cpp LIBS tauguard::record)
tauguard_add_test(test_rate_cap SOURCES test_rate_cap.cpp LIBS tauguard::record)

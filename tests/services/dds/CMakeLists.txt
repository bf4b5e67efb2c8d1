tauguard_add_test(test_stall_recovery SOURCES test_stall_recovery.cpp LIBS tauguard::dds)
# The writer pin of the control streams: pure rules (services/dds/writer_pin.hpp).
tauguard_add_test(test_writer_pin SOURCES test_writer_pin.cpp LIBS tauguard::dds)

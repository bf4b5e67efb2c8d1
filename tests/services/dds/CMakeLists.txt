tauguard_add_test(test_stall_recovery SOURCES test_stall_recovery.cpp LIBS tauguard::dds)
# The writer pin of the control streams: pure rules (services/dds/writer_pin.hpp).
tauguard_add_test(test_writer_pin SOURCES test_writer_pin.cpp LIBS tauguard::dds)
# dds::Reader made and destroyed while samples arrive from another process (domain 118).
tauguard_add_test(test_reader_lifecycle SOURCES test_reader_lifecycle.cpp
  LIBS tauguard::dds tauguard::msgs)
# The observers' copies of the control streams (services/dds/observer_copy.hpp; domains 173, 174).
tauguard_add_test(test_observer_copy SOURCES test_observer_copy.cpp
  LIBS tauguard::dds tauguard::msgs tauguard_test_alloc)

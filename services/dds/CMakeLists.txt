# Fast DDS plumbing shared by every process: participant from XML profiles, typed endpoints,
# the writer pin of the control streams (pure, services/dds/writer_pin.hpp), the observers' copies
# of the control streams (observer_copy.hpp).
add_library(tauguard_dds participant.cpp writer_pin.cpp observer_copy.cpp)
add_library(tauguard::dds ALIAS tauguard_dds)
target_include_directories(tauguard_dds PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_dds PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_dds PUBLIC tauguard::msgs tauguard::common fastrtps fastcdr)

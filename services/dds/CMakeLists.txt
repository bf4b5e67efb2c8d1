# Fast DDS plumbing shared by every process: participant from XML profiles, typed endpoints.
add_library(tauguard_dds participant.cpp)
add_library(tauguard::dds ALIAS tauguard_dds)
target_include_directories(tauguard_dds PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_dds PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_dds PUBLIC tauguard::msgs tauguard::common fastrtps fastcdr)

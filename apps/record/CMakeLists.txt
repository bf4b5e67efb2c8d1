# MCAP recordings of the DDS topics, their replay, the topic tap tauguard_viz shares, and
# tauguard target (task_target).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
# The IDL text compiled in: the omgidl schema written into every recording and advertised by the
# viewer (configure_file re-runs when the IDL changes).
file(READ ${CMAKE_SOURCE_DIR}/idl/tauguard_msgs.idl TAUGUARD_IDL_TEXT)
configure_file(idl_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp @ONLY)
add_library(tauguard_record
  canonical.cpp mcap_writer.cpp mcap_reader.cpp mcap_stats.cpp topic_tap.cpp mcap_recorder.cpp record_commands.cpp
  target_command.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp)
add_library(tauguard::record ALIAS tauguard_record)
target_include_directories(tauguard_record PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(tauguard_record PRIVATE ${TAUGUARD_WARNINGS})
target_link_libraries(tauguard_record PUBLIC tauguard::node tauguard::common tauguard::law
  PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)

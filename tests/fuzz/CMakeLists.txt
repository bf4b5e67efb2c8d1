# The libFuzzer targets (fuzz/, issue 7) as one CI test: scripts/fuzz.sh builds them with clang,
# ASan and UBSan into <build>/fuzz and runs each for 100 000 executions with a fixed seed (a
# reproducible run), after replaying the reproducers of every bug found so far. It fails on a
# crash, a sanitizer report, a broken invariant, or a target that did not reach 100 000.
# It uses both cores (two targets at a time), so it runs alone.
add_test(NAME fuzz_100k COMMAND ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh 100000)
set_tests_properties(fuzz_100k PROPERTIES
  ENVIRONMENT "TAUGUARD_FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz"
  PROCESSORS 2 RUN_SERIAL TRUE TIMEOUT 2400)

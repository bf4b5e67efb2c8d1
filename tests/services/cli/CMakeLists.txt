tauguard_add_test(test_inspect_model SOURCES test_inspect_model.cpp LIBS tauguard_model yaml-cpp GTest::gmock)
add_dependencies(test_inspect_model tauguard)

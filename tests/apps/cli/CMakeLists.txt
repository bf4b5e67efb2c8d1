tauguard_add_test(test_inspect_model SOURCES test_inspect_model.cpp LIBS tauguard::model yaml-cpp GTest::gmock)
add_dependencies(test_inspect_model tauguard)
tauguard_add_test(test_inspect_distances SOURCES test_inspect_distances.cpp LIBS tauguard::cli)
tauguard_add_test(test_documented_figures SOURCES test_documented_figures.cpp LIBS tauguard::cli yaml-cpp)

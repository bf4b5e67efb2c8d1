tauguard_add_test(test_urdf_loader SOURCES test_urdf_loader.cpp LIBS tauguard::model GTest::gmock)
tauguard_add_test(test_kinematics SOURCES test_kinematics.cpp LIBS tauguard::model)
tauguard_add_test(test_dynamics SOURCES test_dynamics.cpp LIBS tauguard::model tauguard::test_alloc GTest::gmock)
tauguard_add_test(test_dynamics_vs_mujoco SOURCES test_dynamics_vs_mujoco.cpp LIBS tauguard::model tauguard::mujoco)

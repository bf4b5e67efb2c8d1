tauguard_add_test(test_urdf_loader SHARED_ROBOTS SOURCES test_urdf_loader.cpp LIBS tauguard::model GTest::gmock)
tauguard_add_test(test_kinematics SHARED_ROBOTS SOURCES test_kinematics.cpp LIBS tauguard::model)
tauguard_add_test(test_dynamics SHARED_ROBOTS SOURCES test_dynamics.cpp LIBS tauguard::model tauguard::test_alloc GTest::gmock)
tauguard_add_test(test_dynamics_vs_mujoco SHARED_ROBOTS SOURCES test_dynamics_vs_mujoco.cpp LIBS tauguard::model tauguard::mujoco)

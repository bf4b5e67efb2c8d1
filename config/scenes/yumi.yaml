# The YuMi scene (issue 16): two arms; the right gripper passes in front of the left one, as the
# right hand passes the left in the paper's Exp. #2. Made with the commands of docs/own-robot.md:
# `tauguard fit` wrote the model and its pair matrix (config/robots/fitted/yumi.*).
name: yumi
duration: 8.0
start_delay: 1.0
robot: {collision: ../robots/fitted/yumi.collision.yaml}
controller: yumi.controller.yaml
watch: [gripper_r_base, gripper_l_base]
# Grippers in front of the body, 0.28 m apart, every joint at least 0.35 rad inside its limits,
# no kept pair penetrating (found by sampling, the left arm the mirror of the right).
q0: [1.488, -1.469, -1.429, 0.201, 1.946, -0.029, -0.462, 0.02, 0.02,
     -1.488, -1.469, 1.429, 0.201, -1.946, -0.029, 0.462, 0.02, 0.02]
task:
  link: gripper_r_base
  waypoints:
    - {offset: [0.05, 0.30, 0.05], duration: 2.5}   # to where the left gripper is
    - {offset: [0.0, 0.0, 0.0], duration: 2.5}      # and back

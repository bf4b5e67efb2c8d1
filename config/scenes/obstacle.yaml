# The obstacle scene (issue 14, docs/obstacles.md): justin19 holds its right TCP where it starts
# (the hand task of level b) while the scripted sphere of obstacle.obstacles.yaml (r = 0.1 m,
# 0.3 m/s) passes through the right arm's workspace and back. The arm yields (the environment
# pairs push it and project the task), the task recovers once the sphere has passed.
# `tauguard demo --scene obstacle` starts the source (`tauguard obstacles --scene FILE`) beside
# the other processes; its clock starts with the bridge's first state.
name: obstacle
duration: 12.0
start_delay: 1.0
robot: {collision: ../robots/justin19.collision.yaml}
controller: obstacle.controller.yaml
obstacles: obstacle.obstacles.yaml
# Home posture of config/robots/README.md: hands in front of the chest, ~0.25 m apart.
q0: [0, 0, 0,
     -0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
task:
  link: right_tcp
  waypoints:
    - {offset: [0.0, 0.0, 0.0], duration: 1.0}   # hold the initial pose

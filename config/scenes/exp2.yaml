# The paper's Experiment #2 scene (Sec. VI, Table III #2, Fig. 15): the right TCP moves along a
# trajectory of 0.8 m in 2 s (cubic time scaling: peak 0.6 m/s) that passes the left hand,
# then back to where it started. Offsets are from the right TCP's initial position (world, m).
name: exp2
duration: 10.0
start_delay: 1.0
# justin19: the hand-made model of config/robots (justin19.collision.yaml, config/robots/README.md).
robot: {collision: ../robots/justin19.collision.yaml}
controller: exp2.controller.yaml
# Home posture of config/robots/README.md: hands in front of the chest, ~0.25 m apart.
q0: [0, 0, 0,
     -0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
task:
  link: right_tcp
  waypoints:
    - {offset: [-0.38, 0.65, 0.25], duration: 2.0}   # 0.79 m, over the left hand
    - {offset: [0.0, 0.0, 0.0], duration: 2.0}       # and back

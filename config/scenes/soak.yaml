# The soak scene (`tauguard soak`): Experiment #2's trajectory (config/scenes/exp2.yaml), the
# right TCP past the left hand and back, repeated for as long as the run lasts, so that
# activations, contact-pair sets and the null-space hierarchy keep changing.
name: soak
duration: 600.0
start_delay: 1.0
repeat: true
# justin19: the hand-made model of config/robots (justin19.collision.yaml, config/robots/README.md).
robot: {collision: ../robots/justin19.collision.yaml}
controller: exp2.controller.yaml
q0: [0, 0, 0,
     -0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
task:
  link: right_tcp
  waypoints:
    - {offset: [-0.38, 0.65, 0.25], duration: 2.0}
    - {offset: [0.0, 0.0, 0.0], duration: 2.0}

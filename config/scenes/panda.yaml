# The Panda scene (issue 16): one arm; its hand goes down and in beside its own base (12 cm from
# it) and back, its wrist and finger pairs within the field throughout. Deeper trajectories
# (0.5-0.55 m down) drive the simulated wrist (panda_joint5) beyond 3x its velocity limit, and the
# services refuse such states (docs/own-robot.md).
# Made with the commands of docs/own-robot.md: `tauguard fit` wrote the model and its pair matrix
# (config/robots/fitted/panda.*), nothing in them is hand-edited.
name: panda
duration: 8.0
start_delay: 1.0
robot: {collision: ../robots/fitted/panda.collision.yaml}
controller: panda.controller.yaml
watch: [panda_hand, panda_link0]
# Franka's "ready" posture (fingers open).
q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.035, 0.035]
task:
  link: panda_hand_tcp
  waypoints:
    - {offset: [-0.15, 0.30, -0.45], duration: 3.0}   # down and in, beside the base
    - {offset: [0.0, 0.0, 0.0], duration: 3.0}        # and back

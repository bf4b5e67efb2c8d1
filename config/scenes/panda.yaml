# The Panda scene (issue 16): one arm; its hand is sent down and in beside its own base, to a
# target near an arm singularity, and back; its wrist and finger pairs are within the field
# throughout. The hand stops 13 cm from the base, 22 cm short of the target: the impedance's
# regularisation (panda.controller.yaml, lambda_reg) yields there. With the paper's 1e-6 the wrist
# spun beyond 4x its velocity limit and the services refused those states (docs/own-robot.md).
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
    - {offset: [-0.25, 0.20, -0.55], duration: 3.0}   # down and in, beside the base
    - {offset: [0.0, 0.0, 0.0], duration: 3.0}        # and back

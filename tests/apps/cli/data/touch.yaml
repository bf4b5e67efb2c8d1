# The right TCP is driven into the left hand (offset: from the right TCP to the left hand at
# the home posture) under touch.controller.yaml, which barely repels: the hands touch.
name: touch
duration: 3.0
start_delay: 0.2
robot: {collision: ../../../../config/robots/justin19.collision.yaml}
controller: touch.controller.yaml
q0: [0, 0, 0,
     -0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
waypoints:
  - {offset: [-0.12, 0.25, 0.0], duration: 1.5}

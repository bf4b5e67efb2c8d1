# Test scene: the right hand starts moving towards the left one almost at once, so a few
# hundred lockstep cycles cross the activation boundaries (z2 = 0.13 m, d0 = 0.10 m).
name: reach
duration: 1.0
start_delay: 0.02
controller: ../../../../config/scenes/exp2.controller.yaml
q0: [0, 0, 0,
     -0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
waypoints:
  - {offset: [0.0, 0.20, 0.0], duration: 0.4}

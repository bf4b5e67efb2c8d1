# Test scene of the multi-process lockstep with an obstacle source (test_obstacle_lockstep):
# justin19 in its home posture (right TCP at (0.650, -0.126, 1.110) m) raises its right hand by
# 5 cm while the pendulum of obstacle_reach.obstacles.yaml swings a sphere through the space
# above it, so environment pairs enter and leave the report and exert force.
name: obstacle_reach
duration: 1.0
start_delay: 0.02
controller: ../../../../config/controller.yaml
q0: [0, 0, 0,
     -0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
waypoints:
  - {offset: [0.0, 0.0, 0.05], duration: 0.3}

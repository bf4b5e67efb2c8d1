# Experiment #1: the home posture of config/robots/README.md with the left shoulder turned out
# (left_arm_joint_1 -0.95 instead of -0.60), so the hands start 0.197 m apart, outside d0 = 0.15 m.
# The experiment (apps/experiments/humanoid.cpp) adds the rest: every joint but the left arm's braked at
# this q0 (sim_bridge --lock-joints) and the throw, an initial velocity of the left arm toward the
# right hand (sim_bridge --dq0). The waypoint is never used (cartesian.enabled is false).
name: exp1
duration: 3.0
start_delay: 0.0
q0: [0, 0, 0,
     -0.95, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
waypoints:
  - {offset: [0.0, 0.0, 0.0], duration: 1.0}

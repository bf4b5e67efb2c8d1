# Experiment #1: the home posture of config/robots/README.md with the left shoulder turned out
# (left_arm_joint_1 -0.95 instead of -0.60), so the hands start 0.20 m apart, outside d0 = 0.15 m. The left arm is given an initial velocity toward the right hand by the
# experiment itself; every other joint is held (brakes). The waypoint is never used
# (cartesian.enabled is false).
name: exp1
duration: 1.5
start_delay: 0.0
q0: [0, 0, 0,
     -0.95, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
waypoints:
  - {offset: [0.0, 0.0, 0.0], duration: 1.0}

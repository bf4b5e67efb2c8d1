# The obstacle source of test_obstacle_lockstep (`tauguard obstacles --scene FILE`): a sphere
# (r 0.1 m) on a 0.7 m pendulum above justin19's right hand, swinging across it (in y) with a
# period of 1.5 s: at the bottom its surface is a few cm from the hand, at the ends of the
# swing 0.24 m to the side and farther (still within the reporting distance, still a force).
# Its largest speed is 1.0 m/s, near the ends much less. A static
# capsule, tilted, beside the left forearm stays within the reporting distance.
source: lockstep_test
rate_hz: 100
lifetime_s: 0.5
obstacles:
  - id: 1
    shape: sphere
    radius: 0.1
    pendulum: {pivot: [0.65, -0.126, 2.0], length: 0.7, axis: [1, 0, 0], amplitude: 0.35, period_s: 1.5}
  - id: 2
    shape: capsule
    radius: 0.04
    half_length: 0.15
    rpy: [0.3, 0.5, 0.2]
    position: [0.55, 0.45, 1.05]

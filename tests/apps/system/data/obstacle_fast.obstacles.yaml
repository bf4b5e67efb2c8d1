# The obstacle source of test_obstacle_lockstep's over-the-bound run (`tauguard obstacles --scene
# FILE`): a sphere (r 0.1 m) 0.19 m above justin19's right TCP (its surface a few cm above the
# hand), moving back and forth across it (in y, 0.2 m each way) at a constant 1.0 m/s, so every
# report that names it names it at 1.0 m/s, twice the bound of obstacle_slow_bound.controller.yaml,
# however fast the lockstep run goes (a pendulum is slow near the ends of its swing, and a run
# of 600 states as fast as possible can lie there entirely).
source: lockstep_fast
rate_hz: 100
lifetime_s: 0.5
obstacles:
  - id: 1
    shape: sphere
    radius: 0.1
    waypoints: {points: [[0.65, -0.226, 1.30], [0.65, -0.026, 1.30]], speed: 1.0, mode: back_and_forth}

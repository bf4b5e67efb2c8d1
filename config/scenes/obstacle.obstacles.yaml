# The obstacle source of the obstacle scene (issue 14, docs/obstacles.md), for
# `tauguard obstacles --scene config/scenes/obstacle.obstacles.yaml`: justin19 in its home
# posture (config/robots/README.md: right TCP at (0.650, -0.126, 1.110) m) holds its hand task
# while a sphere of 0.1 m radius moves through the right arm's workspace at 0.3 m/s, 0.19 m
# above the TCP's height, from the robot's right across to the middle and back, after 1 s
# (once: 0.8 m each way, back at its start at 6.33 s, then it rests there).
source: scripted
rate_hz: 100
lifetime_s: 0.1
obstacles:
  - id: 1
    shape: sphere
    radius: 0.1
    waypoints:
      points: [[0.65, -0.75, 1.30], [0.65, 0.05, 1.30], [0.65, -0.75, 1.30]]
      speed: 0.3
      start_s: 1.0
      mode: stop
  - id: 2                  # a static table top under the hands, 25 cm below them
    shape: swept_rectangle
    radius: 0.01
    half_extents: [0.25, 0.5, 0.0]
    position: [0.75, 0.0, 0.8]

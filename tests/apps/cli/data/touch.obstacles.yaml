# A sphere through the right TCP at its home position (0.650, -0.126, 1.110) m.
source: touch
rate_hz: 100
lifetime_s: 0.1
obstacles:
  - id: 1
    shape: sphere
    radius: 0.1
    waypoints: {points: [[0.65, -0.75, 1.11], [0.65, 0.05, 1.11]], speed: 0.3, start_s: 0.5, mode: stop}

# An obstacle scene with a bad field: a waypoint speed of 0.
source: bad
obstacles:
  - id: 1
    shape: sphere
    radius: 0.1
    waypoints: {points: [[0, 0, 1], [1, 0, 1]], speed: 0.0}

# test_viz_live's obstacle source (tauguard obstacles, wall clock): a static sphere 0.15 m beside
# justin19's left TCP at the home posture (config/robots/README.md: (0.650, 0.126, 1.110) m), in
# the collision server's reach, so robot-obstacle pairs are reported and drawn, and a table top
# 25 cm under the hands. The lifetime is generous: the test's machine is loaded.
source: viz_live
rate_hz: 100
lifetime_s: 1.0
obstacles:
  - id: 1
    shape: sphere
    radius: 0.05
    position: [0.65, 0.276, 1.11]
  - id: 2
    shape: swept_rectangle
    radius: 0.01
    half_extents: [0.25, 0.5, 0.0]
    position: [0.75, 0.0, 0.8]

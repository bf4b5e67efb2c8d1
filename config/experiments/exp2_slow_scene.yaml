# Experiment #2 at a lower speed: the path of exp2_scene.yaml (0.80 m over the left hand and
# back), 3 s per leg instead of 2 s (cubic time scaling: peak 1.5 x 0.267 m/s = 0.40 m/s).
# The paper gives neither the path nor its speed; the torque rate of the Cartesian impedance
# itself scales with the speed (at 0.60 m/s its own LP20 rate is 80 Nm/s, above the paper's
# 60 Nm/s before any projection). At 0.40 m/s the impedance's own rate is below 60 Nm/s, and
# the claim of Fig. 14 (the projection keeps |d/dt tau_sec,proj| below 60 Nm/s) is asserted
# on this run (apps/experiments/exp23.cpp, docs/experiments.md).
name: exp2_slow
duration: 8.0
start_delay: 1.0
controller: exp2.yaml
q0: [0, 0, 0,
     -0.70, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
waypoints:
  - {offset: [-0.38316, 0.65540, 0.25208], duration: 3.0}   # 0.80 m, over the left hand
  - {offset: [0.0, 0.0, 0.0], duration: 3.0}                # and back

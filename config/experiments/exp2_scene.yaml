# Experiment #2 (Sec. VI, Fig. 15): the right TCP along 0.80 m in 2 s (cubic time scaling: peak
# 1.5 x 0.40 m/s = 0.60 m/s) over the left hand, then back; 1 s hold before, 1 s settle after.
# The offset is config/scenes/exp2.yaml's direction (-0.38, 0.65, 0.25), scaled to 0.80 m.
# The other joints are held by the posture task (the sim_bridge has no brakes, so the same
# set-up runs in process and as processes); see docs/experiments.md. The home posture with
# left_arm_joint_1 at -0.70 (not -0.60): the hands start outside z2 = 0.13 m, all activations 0.
name: exp2
duration: 6.0
start_delay: 1.0
controller: exp2.yaml
q0: [0, 0, 0,
     -0.70, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
waypoints:
  - {offset: [-0.38316, 0.65540, 0.25208], duration: 2.0}   # 0.80 m, over the left hand
  - {offset: [0.0, 0.0, 0.0], duration: 2.0}                # and back

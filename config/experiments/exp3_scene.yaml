# Experiment #3 (Fig. 16): the right TCP is commanded into the left hand (0.25 m in +y from the
# home posture puts it at the left TCP), reached after 1.5 s; from t = 3 s a continuous
# trajectory leads back to the initial pose.
name: exp3
duration: 5.0
start_delay: 0.0
controller: exp3.yaml
q0: [0, 0, 0,
     -0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
waypoints:
  - {offset: [0.0, 0.25, 0.0], duration: 1.5}
  - {offset: [0.0, 0.25, 0.0], duration: 1.5}
  - {offset: [0.0, 0.0, 0.0], duration: 1.5}

# Experiment #1: config/bridge.yaml, except for the start. The bridge starts in safe torque
# (g(q) - safe_damping * dq) and blends into the controller's commands over ramp_time; with the
# defaults (2 Nms/rad, 0.2 s) that brakes the thrown arm: 0.10 J of the 0.5 J throw were gone
# before the hand reached the field, and more on the way in than on the way out (the hand
# enters d0 inside the ramp). Here the safe torque of the first cycle is gravity compensation
# alone and the controller takes over in the next cycle: what the paper's robot does, already
# running in gravity compensation when the user throws the arm.
bridge:
  period: 0.001
  watchdog_cycles: 3
  max_command_age_cycles: 3
  ramp_time: 0.001          # one cycle: the controller's commands from state 1 on
  torque_rate_limit: 2000.0
  safe_damping: 0.0         # the first cycle: g(q) only
  lockstep_timeout: 2.0
  command_budget: 0.0007

# Bridge parameters for the fault tests: a short lockstep time-out, so that cycles without a
# controller pass quickly; everything else as config/bridge.yaml.
bridge:
  period: 0.001
  watchdog_cycles: 3
  max_command_age_cycles: 3
  ramp_time: 0.05
  torque_rate_limit: 2000.0
  safe_damping: 2.0
  lockstep_timeout: 0.02
  command_budget: 0.0007

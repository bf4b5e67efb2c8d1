# Bridge parameters for the real-time test on a lossy network (tests/apps/netns/): as
# config/bridge.yaml but a 40-cycle watchdog. With 5 % of the datagrams lost into every
# namespace, about one cycle in ten gets no command (state or command lost); three such cycles
# in a row, which trip the default 3-cycle watchdog, come once or twice a second (11 and 18
# trips in 8 s measured), forty in a row never, while an outage of the bridge's link trips it
# within 40 ms. 40 rather than 20: with 20, one run in about ten tripped once more while other
# real-time processes (priority 80) and CPU hogs shared the 2-core test machine.
bridge:
  period: 0.001
  watchdog_cycles: 40
  max_command_age_cycles: 3
  ramp_time: 0.2
  torque_rate_limit: 2000.0
  safe_damping: 2.0
  lockstep_timeout: 2.0
  command_budget: 0.0007

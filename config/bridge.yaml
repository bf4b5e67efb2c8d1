# Bridge parameters (sim_bridge and robot_bridge), validated at start-up.
bridge:
  period: 0.001              # control period [s]
  watchdog_cycles: 5         # cycles without a fresh valid command -> safe torque (sized from the soak: docs/latency.md)
  max_command_age_cycles: 3  # a command answering an older state is stale and ignored
  ramp_time: 0.2             # safe torque -> commanded torque, C1 ramp [s]
  torque_rate_limit: 2000.0  # per joint [Nm/s]: at most 2 Nm change per 1 ms cycle
  safe_damping: 2.0          # joint damping of the safe torque [Nms/rad]
  lockstep_timeout: 2.0      # lockstep: wait this long for the command answering a state [s]
  command_budget: 0.0007     # real time: wait this long in each cycle for the command answering its state [s]
  deferred_state_within: 0.0003  # real time: the collision server's copy of each state goes out once the command is in, and this long after the state at the latest [s] (docs/dds.md)

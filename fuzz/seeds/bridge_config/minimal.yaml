bridge: {period: 0.002, watchdog_cycles: 5, max_command_age_cycles: 0, ramp_time: 0.01, torque_rate_limit: 500, safe_damping: 0}

# config/controller.yaml with environment.max_obstacle_speed 0.5 m/s (test_obstacle_lockstep: an obstacle over the bound is counted and logged).
# Defaults: the paper's Table III, experiment #2 (Dietrich et al., T-RO 2012).

collision:
  F_max: 30.0          # [N]   maximum repulsive force F_rep(0), Eq. (8)
  d0: 0.10             # [m]   extent of the repulsive field, Eq. (7)
  zeta: 0.5            # [-]   damping ratio of each pair, Eq. (22)
  max_pairs: 64        # [-]   workspace capacity; the paper uses n_p = 35
  form: two_row        # two_row: Eqs. (42)-(44) | relative: one-row form J_j - J_i
  priority: identity   # identity: fixed order by (link_a, link_b, volume_a, volume_b), continuous
                       # distance: most critical first, re-sorted each cycle (jumps when two
                       #           partially active pairs swap: projectors do not commute)
                       # input: the caller's order; the collision server reports sorted by
                       #        distance, so in the process system this is distance order (jumps)

transition:
  shape: cubic         # cubic: Eq. (38), Table II | affine: constant slope, 2/3 of the interval
  z1: 0.05             # [m]   full activation (lower level fully locked) at and below z1
  z2: 0.13             # [m]   free above z2
  N_prime_max: 18.8    # [1/m] consistency check: z2 = z1 + 1.5 / N'_max (Table III)
  # Alternatively give the torque-rate limit of Eq. (39) instead of z2 / N_prime_max:
  # torque_rate: {tau_dot_max: 60.0, z_dot_max: 0.25, tau_sec_max: 20.0}
  sigma_lo: 0.001      # [m/rad] rank shaping of a projector direction: off below
  sigma_hi: 0.01       # [m/rad] ... fully shaped by a_des above

environment:           # robot-obstacle pairs (issue 14, docs/obstacles.md): the same law, own parameters
  F_max: 30.0          # [N]   Eq. (8)
  d0: 0.10             # [m]   Eq. (7)
  zeta: 0.7            # [-]   damping (22) with the robot side's reflected mass only, on the relative velocity
  z1: 0.05             # [m]   activation shaping, Eq. (38)
  z2: 0.13             # [m]
  project: true        # environment pairs project level b (after the self pairs)
  fade_time: 0.2
  max_obstacle_speed: 0.5  # [m/s] below the sphere of obstacle_fast.obstacles.yaml (1.0 m/s)

mode: shaped           # shaped | classical (Eqs. (24)-(31), hard switch, comparison only)
classical_epsilon: 0.001
gravity_compensation: true
safe_joint_damping: 2.0   # [Nms/rad] D_safe: M(q) not positive definite -> tau = g(q) - D_safe dq (as the bridge's
                          # safe torque); the controller's --lock-damping (D_lock) is not added to it

joint_limits:          # upper level a: unilateral joint-limit constraints
  enabled: true
  tau_max: 10.0        # [Nm]  field maximum at the limit
  d0: 0.15             # [rad] field extent from the limit
  zeta: 0.7
  z1: 0.05             # [rad] from the limit
  z2: 0.20             # [rad]

cartesian:             # lower level b: 6-DOF Cartesian impedance
  enabled: true
  link: right_tcp
  K_t: 500.0           # [N/m]    Table III
  K_r: 100.0           # [Nm/rad] Table III
  zeta: 0.7
  lambda_reg: 1.0e-6

posture:               # below the impedance, in its null space
  enabled: false
  stiffness: 10.0      # [Nm/rad]
  zeta: 0.7

# Controller parameters of the Panda scene (panda.yaml), from exp2.controller.yaml.
# The field is sized for the Panda, not for Justin: at its ready posture the paper's d0 = 0.1 m
# reaches 47 pairs of the fitted model (panda_link5-panda_link7 is never more than 15 mm apart,
# see config/robots/fitted/panda.fit.txt), whose forces hold the hand 20 cm off its target.
# d0 = 0.05 m, z1 = 0.015 m, z2 = 0.05 m (N'_max = 1.5 / (z2 - z1)); cartesian.lambda_reg 1e-3;
# the rest as Table III #2.

collision:
  F_max: 30.0          # [N]   maximum repulsive force F_rep(0), Eq. (8)
  d0: 0.05             # [m]   extent of the repulsive field, Eq. (7)
  zeta: 0.5            # [-]   damping ratio of each pair, Eq. (22)
  max_pairs: 64        # [-]   n_p: the fitted models report up to 64 pairs
  form: two_row        # two_row: Eqs. (42)-(44) | relative: one-row form J_j - J_i
  priority: identity   # identity: fixed order by (link_a, link_b, volume_a, volume_b), continuous
  project: all         # the impedance in the null space of every active pair
                       # distance: most critical first, re-sorted each cycle (jumps when two
                       #           partially active pairs swap: projectors do not commute)
                       # input: order as reported by the collision server

transition:
  shape: cubic         # cubic: Eq. (38), Table II | affine: constant slope, 2/3 of the interval
  z1: 0.015            # [m]   full activation (lower level fully locked) at and below z1
  z2: 0.05             # [m]   free above z2
  N_prime_max: 42.857    # [1/m] consistency check: z2 = z1 + 1.5 / N'_max (Table III)
  # Alternatively give the torque-rate limit of Eq. (39) instead of z2 / N_prime_max:
  # torque_rate: {tau_dot_max: 60.0, z_dot_max: 0.25, tau_sec_max: 20.0}
  sigma_lo: 0.001      # [m/rad] rank shaping of a projector direction: off below
  sigma_hi: 0.01       # [m/rad] ... fully shaped by a_des above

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
  link: panda_hand_tcp
  K_t: 500.0           # [N/m]    Table III
  K_r: 100.0           # [Nm/rad] Table III
  zeta: 0.7
  lambda_reg: 1.0e-3   # [1/kg] of the task's J M^-1 J^T: the trajectory ends near an arm singularity,
                       # where 1e-6 drove the wrist beyond 4x its velocity limit (docs/own-robot.md)

posture:               # below the impedance, in its null space
  enabled: true
  stiffness: 60.0      # [Nm/rad] holds the joints the paper locks (left arm, torso, neck)
  zeta: 0.7

# Experiment #1 (Sec. II-D, Table I): self-collision avoidance alone, gravity compensation only.
# tauguard experiment exp1 runs it once per damping ratio; it replaces the collision.zeta line.
collision:
  F_max: 25.0          # [N]   Table I
  d0: 0.15             # [m]   Table I
  zeta: 0.0            # [-]   Table I: 0, 0.7, 1.0, 1.3 (set per run)
  max_pairs: 35        # n_p   Table I
  form: two_row
  priority: identity
transition:            # no lower level in this experiment: the projectors have nothing to act on
  shape: cubic
  z1: 0.05
  z2: 0.13
mode: shaped
gravity_compensation: true
joint_limits:
  enabled: false       # nothing but gravity compensation and the repulsive fields (Sec. II-D)
cartesian:
  enabled: false
posture:
  enabled: false

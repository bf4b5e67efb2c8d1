# Experiment #2 (Sec. VI, Table III #2): the Cartesian impedance of the right TCP projected into
# the null space of the left hand - right hand pair only.
collision:
  F_max: 30.0          # [N]      Table III
  d0: 0.10             # [m]      Table III
  zeta: 0.5            # [-]      Table III
  max_pairs: 35
  form: two_row
  priority: identity
  project: [[left_hand, right_hand]]   # "projected into the null space of the self-collision avoidance between the left and the right hand"
transition:
  shape: cubic
  z1: 0.05             # [m]      Table III
  z2: 0.13             # [m]      Table III
  N_prime_max: 18.8    # [1/m]    Table III (checked: 1.5 / 0.08 = 18.75)
mode: shaped
gravity_compensation: true
joint_limits:          # as the demo's exp2.controller.yaml: without it the stretched right arm runs into its MuJoCo joint limits
  enabled: true
  tau_max: 10.0
  d0: 0.15
  zeta: 0.7
  z1: 0.05
  z2: 0.20
cartesian:
  enabled: true
  link: right_tcp
  K_t: 500.0           # [N/m]    Table III
  K_r: 100.0           # [Nm/rad] Table III
  zeta: 0.7
  lambda_reg: 1.0e-6
posture:               # holds the joints the paper locks (left arm, torso, neck), in the impedance's null space
  enabled: true
  stiffness: 60.0
  zeta: 0.7

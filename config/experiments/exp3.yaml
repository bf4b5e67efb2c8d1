# Experiment #3 (Sec. VI, Table III #3, Figs. 16, 17): the impedance projected successively into
# the null spaces of three contact-point pairs: right hand - left hand, right wrist - left hand,
# right hand - left wrist ("wrist" = the *_arm_link_7 capsule between the wrist and the hand).
collision:
  F_max: 30.0          # [N]      Table III
  d0: 0.10             # [m]      Table III
  zeta: 0.5            # [-]      Table III
  max_pairs: 64        # Table III gives no n_p; 64 = the report capacity, so that nothing is truncated at 0.20 m
  form: two_row
  priority: project    # cpp 1, 2, 3 in the order of the project list (the paper's text)
  project: [[left_hand, right_hand], [left_hand, right_arm_link_7], [left_arm_link_7, right_hand]]
transition:
  shape: cubic
  z1: 0.02             # [m]      Table III
  z2: 0.18             # [m]      Table III
  N_prime_max: 9.4     # [1/m]    Table III (1.5 / 0.16 = 9.375)
mode: shaped
gravity_compensation: true
joint_limits:
  enabled: false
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

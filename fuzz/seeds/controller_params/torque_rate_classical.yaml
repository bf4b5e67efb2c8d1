# Hand-written fuzz seed: Eq. (39) torque-rate form, relative pair form, a projected pair list,
# classical mode, joint limits, posture.
collision:
  F_max: 30.0
  d0: 0.10
  zeta: 0.5
  max_pairs: 35
  form: relative
  priority: distance
  project: [[left_hand, right_hand], [left_tcp, right_tcp]]
transition:
  shape: affine
  z1: 0.02
  torque_rate: {tau_dot_max: 60.0, z_dot_max: 0.25, tau_sec_max: 20.0}
  sigma_lo: 0.001
  sigma_hi: 0.01
mode: classical
classical_epsilon: 0.001
gravity_compensation: false
joint_limits: {enabled: true, tau_max: 10.0, d0: 0.15, zeta: 0.7, z1: 0.05, z2: 0.20}
cartesian: {enabled: true, link: left_tcp, K_t: 500.0, K_r: 100.0, zeta: 0.7, lambda_reg: 1.0e-6}
posture: {enabled: true, stiffness: 10.0, zeta: 0.7}

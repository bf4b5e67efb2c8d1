collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 8}
transition: {z1: 0.05, torque_rate: {tau_dot_max: 1e300, z_dot_max: 1e-300, tau_sec_max: 1e-300}}
cartesian: {enabled: false}

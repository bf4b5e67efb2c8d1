collision: {F_max: 1e300, d0: 1e-300, zeta: 0.5, max_pairs: 8}
transition: {z1: 0.05, z2: 0.13}
cartesian: {enabled: false}

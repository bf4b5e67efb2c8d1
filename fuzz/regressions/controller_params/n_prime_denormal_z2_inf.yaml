collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 8}
transition: {z1: 0.05, N_prime_max: 1e-320}
cartesian: {enabled: false}

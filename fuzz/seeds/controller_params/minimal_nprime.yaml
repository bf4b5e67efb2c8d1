collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 8, priority: input, project: all}
transition: {z1: 0.05, N_prime_max: 18.8}
cartesian: {enabled: false}

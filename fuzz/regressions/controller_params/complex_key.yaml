[a]: 1
collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 8}

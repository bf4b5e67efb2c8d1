collision: {F_max: 30, d0: 0.1, zeta: 0.5, max_pairs: 8, project: [[{a: 1}, b]]}
transition: {z1: 0.05, z2: 0.13}
cartesian: {enabled: false}

# Collision model of yumi, written by `tauguard fit` from yumi.urdf (format: docs/collision.md).
# Every volume encloses every vertex of its link's meshes (see the fit report).
# Lozenges (sphere-swept rectangles) are written as two swept triangles of one radius.
robot: ../../../../shared/robots/yumi/yumi.urdf
srdf: yumi.srdf
reporting: {d0: 0.03, z2: 0.03, margin: 0.063, max_pairs: 64}
volumes:
  - {name: yumi_body_1_a, link: yumi_body, type: swept_triangle, vertices: [[0.037019, 0.100247, 0.00468], [-0.304419, 0.132804, 0.018665], [-0.327799, -0.111827, 0.017344]], radius: 0.118673}
  - {name: yumi_body_1_b, link: yumi_body, type: swept_triangle, vertices: [[0.037019, 0.100247, 0.00468], [-0.327799, -0.111827, 0.017344], [0.013639, -0.144384, 0.003359]], radius: 0.118673}
  - {name: yumi_body_2, link: yumi_body, type: capsule, a: [-0.258787, 0.00113, 0.279991], b: [-0.100892, -0.00004, 0.326358], radius: 0.202553}
  - {name: yumi_link_1_r, link: yumi_link_1_r, type: capsule, a: [-0.000699, 0.0008, 0.006763], b: [0.031534, -0.035985, 0.093157], radius: 0.062002}
  - {name: yumi_link_2_r, link: yumi_link_2_r, type: capsule, a: [-0.00067, 0.000111, -0.029663], b: [-0.030118, 0.131774, -0.000198], radius: 0.062584}
  - {name: yumi_link_3_r, link: yumi_link_3_r, type: capsule, a: [-0.041199, -0.03401, 0.07886], b: [-0.000619, -0.000596, 0.027171], radius: 0.052608}
  - {name: yumi_link_4_r_1, link: yumi_link_4_r, type: capsule, a: [0.022843, 0.025446, -0.022884], b: [0.000017, -0.000053, -0.029762], radius: 0.054792}
  - {name: yumi_link_4_r_2, link: yumi_link_4_r, type: capsule, a: [0.040436, 0.137992, -0.00012], b: [0.039085, 0.081005, -0.004862], radius: 0.047762}
  - {name: yumi_link_5_r_1_a, link: yumi_link_5_r, type: swept_triangle, vertices: [[-0.017615, -0.052836, 0.111805], [0.00399, -0.036868, 0.045552], [-0.014177, -0.031846, 0.040838]], radius: 0.028245}
  - {name: yumi_link_5_r_1_b, link: yumi_link_5_r, type: swept_triangle, vertices: [[-0.017615, -0.052836, 0.111805], [-0.014177, -0.031846, 0.040838], [-0.035782, -0.047815, 0.107091]], radius: 0.028245}
  - {name: yumi_link_5_r_2_a, link: yumi_link_5_r, type: swept_triangle, vertices: [[0.027701, -0.02685, 0.024096], [0.016063, 0.022514, 0.014562], [-0.022086, 0.012795, 0.010812]], radius: 0.025048}
  - {name: yumi_link_5_r_2_b, link: yumi_link_5_r, type: swept_triangle, vertices: [[0.027701, -0.02685, 0.024096], [-0.022086, 0.012795, 0.010812], [-0.010448, -0.036569, 0.020346]], radius: 0.025048}
  - {name: yumi_link_6_r_1_a, link: yumi_link_6_r, type: swept_triangle, vertices: [[0.038174, -0.001735, -0.044173], [0.040971, 0.007411, -0.002165], [-0.002199, 0.006197, 0.000975]], radius: 0.03304}
  - {name: yumi_link_6_r_1_b, link: yumi_link_6_r, type: swept_triangle, vertices: [[0.038174, -0.001735, -0.044173], [-0.002199, 0.006197, 0.000975], [-0.004997, -0.00295, -0.041034]], radius: 0.03304}
  - {name: yumi_link_6_r_2, link: yumi_link_6_r, type: capsule, a: [0.007791, -0.018644, -0.001841], b: [0.014966, -0.018747, 0.002559], radius: 0.04997}
  - {name: yumi_link_7_r_a, link: yumi_link_7_r, type: swept_triangle, vertices: [[-0.001859, -0.024777, 0.001007], [0.023567, -0.003211, -0.000103], [0.001745, 0.022448, -0.001464]], radius: 0.013175}
  - {name: yumi_link_7_r_b, link: yumi_link_7_r, type: swept_triangle, vertices: [[-0.001859, -0.024777, 0.001007], [0.001745, 0.022448, -0.001464], [-0.023682, 0.000882, -0.000353]], radius: 0.013175}
  - {name: yumi_link_1_l, link: yumi_link_1_l, type: capsule, a: [-0.000699, 0.0008, 0.006763], b: [0.031534, -0.035985, 0.093157], radius: 0.062002}
  - {name: yumi_link_2_l, link: yumi_link_2_l, type: capsule, a: [-0.00067, 0.000111, -0.029663], b: [-0.030118, 0.131774, -0.000198], radius: 0.062584}
  - {name: yumi_link_3_l, link: yumi_link_3_l, type: capsule, a: [-0.041199, -0.03401, 0.07886], b: [-0.000619, -0.000596, 0.027171], radius: 0.052608}
  - {name: yumi_link_4_l_1, link: yumi_link_4_l, type: capsule, a: [0.022843, 0.025446, -0.022884], b: [0.000017, -0.000053, -0.029762], radius: 0.054792}
  - {name: yumi_link_4_l_2, link: yumi_link_4_l, type: capsule, a: [0.040436, 0.137992, -0.00012], b: [0.039085, 0.081005, -0.004862], radius: 0.047762}
  - {name: yumi_link_5_l_1_a, link: yumi_link_5_l, type: swept_triangle, vertices: [[-0.017615, -0.052836, 0.111805], [0.00399, -0.036868, 0.045552], [-0.014177, -0.031846, 0.040838]], radius: 0.028245}
  - {name: yumi_link_5_l_1_b, link: yumi_link_5_l, type: swept_triangle, vertices: [[-0.017615, -0.052836, 0.111805], [-0.014177, -0.031846, 0.040838], [-0.035782, -0.047815, 0.107091]], radius: 0.028245}
  - {name: yumi_link_5_l_2_a, link: yumi_link_5_l, type: swept_triangle, vertices: [[0.027701, -0.02685, 0.024096], [0.016063, 0.022514, 0.014562], [-0.022086, 0.012795, 0.010812]], radius: 0.025048}
  - {name: yumi_link_5_l_2_b, link: yumi_link_5_l, type: swept_triangle, vertices: [[0.027701, -0.02685, 0.024096], [-0.022086, 0.012795, 0.010812], [-0.010448, -0.036569, 0.020346]], radius: 0.025048}
  - {name: yumi_link_6_l_1_a, link: yumi_link_6_l, type: swept_triangle, vertices: [[0.038174, -0.001735, -0.044173], [0.040971, 0.007411, -0.002165], [-0.002199, 0.006197, 0.000975]], radius: 0.03304}
  - {name: yumi_link_6_l_1_b, link: yumi_link_6_l, type: swept_triangle, vertices: [[0.038174, -0.001735, -0.044173], [-0.002199, 0.006197, 0.000975], [-0.004997, -0.00295, -0.041034]], radius: 0.03304}
  - {name: yumi_link_6_l_2, link: yumi_link_6_l, type: capsule, a: [0.007791, -0.018644, -0.001841], b: [0.014966, -0.018747, 0.002559], radius: 0.04997}
  - {name: yumi_link_7_l_a, link: yumi_link_7_l, type: swept_triangle, vertices: [[-0.001859, -0.024777, 0.001007], [0.023567, -0.003211, -0.000103], [0.001745, 0.022448, -0.001464]], radius: 0.013175}
  - {name: yumi_link_7_l_b, link: yumi_link_7_l, type: swept_triangle, vertices: [[-0.001859, -0.024777, 0.001007], [0.001745, 0.022448, -0.001464], [-0.023682, 0.000882, -0.000353]], radius: 0.013175}
  - {name: gripper_r_base, link: gripper_r_base, type: capsule, a: [-0.000011, 0.003072, 0.021005], b: [0.000019, 0.005156, 0.062726], radius: 0.041906}
  - {name: gripper_r_finger_r_a, link: gripper_r_finger_r, type: swept_triangle, vertices: [[-0.005806, 0.011175, -0.002059], [-0.003413, 0.020434, 0.044215], [-0.003312, 0.005613, 0.047176]], radius: 0.005844}
  - {name: gripper_r_finger_r_b, link: gripper_r_finger_r, type: swept_triangle, vertices: [[-0.005806, 0.011175, -0.002059], [-0.003312, 0.005613, 0.047176], [-0.005706, -0.003647, 0.000902]], radius: 0.005844}
  - {name: gripper_r_finger_l_a, link: gripper_r_finger_l, type: swept_triangle, vertices: [[-0.005806, 0.011175, -0.002059], [-0.003413, 0.020434, 0.044215], [-0.003312, 0.005613, 0.047176]], radius: 0.005844}
  - {name: gripper_r_finger_l_b, link: gripper_r_finger_l, type: swept_triangle, vertices: [[-0.005806, 0.011175, -0.002059], [-0.003312, 0.005613, 0.047176], [-0.005706, -0.003647, 0.000902]], radius: 0.005844}
  - {name: gripper_l_base, link: gripper_l_base, type: capsule, a: [-0.000011, 0.003072, 0.021005], b: [0.000019, 0.005156, 0.062726], radius: 0.041906}
  - {name: gripper_l_finger_r_a, link: gripper_l_finger_r, type: swept_triangle, vertices: [[-0.005806, 0.011175, -0.002059], [-0.003413, 0.020434, 0.044215], [-0.003312, 0.005613, 0.047176]], radius: 0.005844}
  - {name: gripper_l_finger_r_b, link: gripper_l_finger_r, type: swept_triangle, vertices: [[-0.005806, 0.011175, -0.002059], [-0.003312, 0.005613, 0.047176], [-0.005706, -0.003647, 0.000902]], radius: 0.005844}
  - {name: gripper_l_finger_l_a, link: gripper_l_finger_l, type: swept_triangle, vertices: [[-0.005806, 0.011175, -0.002059], [-0.003413, 0.020434, 0.044215], [-0.003312, 0.005613, 0.047176]], radius: 0.005844}
  - {name: gripper_l_finger_l_b, link: gripper_l_finger_l, type: swept_triangle, vertices: [[-0.005806, 0.011175, -0.002059], [-0.003312, 0.005613, 0.047176], [-0.005706, -0.003647, 0.000902]], radius: 0.005844}

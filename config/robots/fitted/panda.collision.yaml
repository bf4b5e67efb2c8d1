# Collision model of panda, written by `tauguard fit` from panda.urdf (format: docs/collision.md).
# Every volume encloses every vertex of its link's meshes (see the fit report).
# Lozenges (sphere-swept rectangles) are written as two swept triangles of one radius.
robot: ../../../../shared/robots/panda/panda.urdf
srdf: panda.srdf
reporting: {d0: 0.05, z2: 0.05, margin: 0.027, max_pairs: 64}
volumes:
  - {name: panda_link0, link: panda_link0, type: capsule, a: [-0.056777, -0.000097, 0.016724], b: [-0.00001, -0.000011, 0.051167], radius: 0.104599}
  - {name: panda_link1, link: panda_link1, type: capsule, a: [0.000255, -0.000186, -0.139718], b: [0.000028, -0.053388, 0.002106], radius: 0.076244}
  - {name: panda_link2, link: panda_link2, type: capsule, a: [-0.00004, -0.141969, 0.000021], b: [-0.000273, 0.003176, 0.053853], radius: 0.075973}
  - {name: panda_link3, link: panda_link3, type: capsule, a: [0.001239, 0.000941, -0.081463], b: [0.082921, 0.042547, 0.000422], radius: 0.069229}
  - {name: panda_link4, link: panda_link4, type: capsule, a: [-0.081976, 0.082751, 0.000212], b: [0.000484, -0.0004, 0.042743], radius: 0.069342}
  - {name: panda_link5, link: panda_link5, type: capsule, a: [0.000072, 0.010365, -0.243826], b: [-0.000006, 0.063856, 0.002986], radius: 0.067289}
  - {name: panda_link6_a, link: panda_link6, type: swept_triangle, vertices: [[0.087455, -0.034036, 0.001345], [0.081374, 0.040173, 0.000019], [-0.016387, 0.032504, 0.019166]], radius: 0.048798}
  - {name: panda_link6_b, link: panda_link6, type: swept_triangle, vertices: [[0.087455, -0.034036, 0.001345], [-0.016387, 0.032504, 0.019166], [-0.010306, -0.041704, 0.020492]], radius: 0.048798}
  - {name: panda_link7, link: panda_link7, type: capsule, a: [0.032915, 0.033028, 0.080676], b: [-0.005098, -0.005101, 0.073279], radius: 0.049275}
  - {name: panda_hand_a, link: panda_hand, type: swept_triangle, vertices: [[-0.007267, 0.081025, 0.044036], [-0.002365, -0.074399, 0.043945], [0.002287, -0.074229, 0.003727]], radius: 0.032829}
  - {name: panda_hand_b, link: panda_hand, type: swept_triangle, vertices: [[-0.007267, 0.081025, 0.044036], [0.002287, -0.074229, 0.003727], [-0.002615, 0.081196, 0.003818]], radius: 0.032829}
  - {name: panda_leftfinger_1_a, link: panda_leftfinger, type: swept_triangle, vertices: [[-0.005682, 0.025623, 0.002325], [-0.005003, 0.021841, 0.052809], [-0.004809, 0.00054, 0.051211]], radius: 0.005855}
  - {name: panda_leftfinger_1_b, link: panda_leftfinger, type: swept_triangle, vertices: [[-0.005682, 0.025623, 0.002325], [-0.004809, 0.00054, 0.051211], [-0.005488, 0.004321, 0.000727]], radius: 0.005855}
  - {name: panda_leftfinger_2_a, link: panda_leftfinger, type: swept_triangle, vertices: [[0.004809, 0.00054, 0.051211], [0.005488, 0.004321, 0.000727], [0.005682, 0.025623, 0.002325]], radius: 0.005855}
  - {name: panda_leftfinger_2_b, link: panda_leftfinger, type: swept_triangle, vertices: [[0.004809, 0.00054, 0.051211], [0.005682, 0.025623, 0.002325], [0.005003, 0.021841, 0.052809]], radius: 0.005855}
  - {name: panda_rightfinger_1_a, link: panda_rightfinger, type: swept_triangle, vertices: [[-0.005488, -0.004321, 0.000727], [-0.004809, -0.00054, 0.051211], [-0.005003, -0.021841, 0.052809]], radius: 0.005855}
  - {name: panda_rightfinger_1_b, link: panda_rightfinger, type: swept_triangle, vertices: [[-0.005488, -0.004321, 0.000727], [-0.005003, -0.021841, 0.052809], [-0.005682, -0.025623, 0.002325]], radius: 0.005855}
  - {name: panda_rightfinger_2_a, link: panda_rightfinger, type: swept_triangle, vertices: [[0.005482, -0.004193, 0.000871], [0.004964, -0.0007, 0.05152], [0.005122, -0.022072, 0.052996]], radius: 0.005837}
  - {name: panda_rightfinger_2_b, link: panda_rightfinger, type: swept_triangle, vertices: [[0.005482, -0.004193, 0.000871], [0.005122, -0.022072, 0.052996], [0.005641, -0.025566, 0.002347]], radius: 0.005837}

# Collision model of panda, written by `tauguard fit` from panda.urdf (format: docs/collision.md).
# Every volume encloses every vertex of its link's meshes (see the fit report).
# Lozenges (sphere-swept rectangles) are written as two swept triangles of one radius.
robot: ../../../../shared/robots/panda/panda.urdf
srdf: panda.srdf
reporting: {d0: 0.05, z2: 0.05, margin: 0.027, max_pairs: 64}
volumes:
  - {name: panda_link0, link: panda_link0, type: capsule, a: [-0.056777, -0.000097, 0.016724], b: [-0.00001, -0.000011, 0.051167], radius: 0.104599}
  - {name: panda_link1_1, link: panda_link1, type: capsule, a: [-0.000075, -0.00008, -0.151441], b: [0.000394, -0.06083, 0.000994], radius: 0.068739}
  - {name: panda_link1_2_a, link: panda_link1, type: swept_triangle, vertices: [[0.025381, -0.036455, 0.062469], [0.040736, 0.02904, -0.106557], [-0.019436, 0.032138, -0.110823]], radius: 0.030591}
  - {name: panda_link1_2_b, link: panda_link1, type: swept_triangle, vertices: [[0.025381, -0.036455, 0.062469], [-0.019436, 0.032138, -0.110823], [-0.034792, -0.033357, 0.058203]], radius: 0.030591}
  - {name: panda_link2_1, link: panda_link2, type: capsule, a: [-0.000004, -0.153846, -0.000256], b: [0.00027, 0.001375, 0.061177], radius: 0.068469}
  - {name: panda_link2_2_a, link: panda_link2, type: swept_triangle, vertices: [[0.031423, 0.058361, 0.033668], [-0.030233, 0.060213, 0.033035], [-0.034852, -0.115772, -0.031947]], radius: 0.029869}
  - {name: panda_link2_2_b, link: panda_link2, type: swept_triangle, vertices: [[0.031423, 0.058361, 0.033668], [-0.034852, -0.115772, -0.031947], [0.026804, -0.117623, -0.031314]], radius: 0.029869}
  - {name: panda_link3, link: panda_link3, type: capsule, a: [0.001239, 0.000941, -0.081463], b: [0.082921, 0.042547, 0.000422], radius: 0.069229}
  - {name: panda_link4, link: panda_link4, type: capsule, a: [-0.081976, 0.082751, 0.000212], b: [0.000484, -0.0004, 0.042743], radius: 0.069342}
  - {name: panda_link5, link: panda_link5, type: capsule, a: [0.000072, 0.010365, -0.243826], b: [-0.000006, 0.063856, 0.002986], radius: 0.067289}
  - {name: panda_link6_1, link: panda_link6, type: capsule, a: [0.008996, -0.003731, 0.008009], b: [0.011403, -0.010037, 0.01197], radius: 0.062124}
  - {name: panda_link6_2_a, link: panda_link6, type: swept_triangle, vertices: [[0.087574, -0.031218, 0.000475], [0.08105, 0.041804, -0.001746], [0.040785, 0.038504, 0.008021]], radius: 0.049111}
  - {name: panda_link6_2_b, link: panda_link6, type: swept_triangle, vertices: [[0.087574, -0.031218, 0.000475], [0.040785, 0.038504, 0.008021], [0.047309, -0.034519, 0.010242]], radius: 0.049111}
  - {name: panda_link7_1_a, link: panda_link7, type: swept_triangle, vertices: [[0.003645, -0.034108, 0.074543], [0.054487, 0.029955, 0.081504], [0.028981, 0.049854, 0.084657]], radius: 0.031594}
  - {name: panda_link7_1_b, link: panda_link7, type: swept_triangle, vertices: [[0.003645, -0.034108, 0.074543], [0.028981, 0.049854, 0.084657], [-0.02186, -0.014209, 0.077695]], radius: 0.031594}
  - {name: panda_link7_2_a, link: panda_link7, type: swept_triangle, vertices: [[0.034745, 0.079373, 0.055923], [0.034712, 0.079277, 0.099314], [-0.047542, -0.005209, 0.099066]], radius: 0.013993}
  - {name: panda_link7_2_b, link: panda_link7, type: swept_triangle, vertices: [[0.034745, 0.079373, 0.055923], [-0.047542, -0.005209, 0.099066], [-0.04751, -0.005114, 0.055675]], radius: 0.013993}
  - {name: panda_hand_1, link: panda_hand, type: capsule, a: [-0.000702, 0.081705, 0.043836], b: [0.000077, -0.088167, 0.041404], radius: 0.028533}
  - {name: panda_hand_2, link: panda_hand, type: capsule, a: [0.000177, -0.078804, 0.006046], b: [0, 0.077537, 0.013752], radius: 0.033596}
  - {name: panda_leftfinger_1_a, link: panda_leftfinger, type: swept_triangle, vertices: [[-0.005682, 0.025623, 0.002325], [-0.005003, 0.021841, 0.052809], [-0.004809, 0.00054, 0.051211]], radius: 0.005855}
  - {name: panda_leftfinger_1_b, link: panda_leftfinger, type: swept_triangle, vertices: [[-0.005682, 0.025623, 0.002325], [-0.004809, 0.00054, 0.051211], [-0.005488, 0.004321, 0.000727]], radius: 0.005855}
  - {name: panda_leftfinger_2_a, link: panda_leftfinger, type: swept_triangle, vertices: [[0.004809, 0.00054, 0.051211], [0.005488, 0.004321, 0.000727], [0.005682, 0.025623, 0.002325]], radius: 0.005855}
  - {name: panda_leftfinger_2_b, link: panda_leftfinger, type: swept_triangle, vertices: [[0.004809, 0.00054, 0.051211], [0.005682, 0.025623, 0.002325], [0.005003, 0.021841, 0.052809]], radius: 0.005855}
  - {name: panda_rightfinger_1_a, link: panda_rightfinger, type: swept_triangle, vertices: [[-0.005488, -0.004321, 0.000727], [-0.004809, -0.00054, 0.051211], [-0.005003, -0.021841, 0.052809]], radius: 0.005855}
  - {name: panda_rightfinger_1_b, link: panda_rightfinger, type: swept_triangle, vertices: [[-0.005488, -0.004321, 0.000727], [-0.005003, -0.021841, 0.052809], [-0.005682, -0.025623, 0.002325]], radius: 0.005855}
  - {name: panda_rightfinger_2_a, link: panda_rightfinger, type: swept_triangle, vertices: [[0.005482, -0.004193, 0.000871], [0.004964, -0.0007, 0.05152], [0.005122, -0.022072, 0.052996]], radius: 0.005837}
  - {name: panda_rightfinger_2_b, link: panda_rightfinger, type: swept_triangle, vertices: [[0.005482, -0.004193, 0.000871], [0.005122, -0.022072, 0.052996], [0.005641, -0.025566, 0.002347]], radius: 0.005837}

# Collision model of panda, written by `tauguard fit` from panda.urdf (format: docs/collision.md).
# Every volume encloses every vertex of its link's meshes (see the fit report).
# Lozenge corners are written to the nanometre (the reader takes them as an exact rectangle).
robot: ../../../../shared/robots/panda/panda.urdf
srdf: panda.srdf
reporting: {d0: 0.05, z2: 0.05, margin: 0.027, max_pairs: 64}
volumes:
  - {name: panda_link0, link: panda_link0, type: capsule, a: [-0.056777, -0.000097, 0.016724], b: [-0.00001, -0.000011, 0.051167], radius: 0.104599}
  - {name: panda_link1_1, link: panda_link1, type: capsule, a: [-0.000075, -0.00008, -0.151441], b: [0.000394, -0.06083, 0.000994], radius: 0.068739}
  - {name: panda_link1_2, link: panda_link1, type: lozenge, corners: [[0.025380672, -0.036455091, 0.062469348], [0.040736371, 0.029039545, -0.106556761], [-0.019436401, 0.03213755, -0.110822919], [-0.034792099, -0.033357086, 0.05820319]], radius: 0.030591}
  - {name: panda_link2_1, link: panda_link2, type: capsule, a: [-0.000004, -0.153846, -0.000256], b: [0.00027, 0.001375, 0.061177], radius: 0.068469}
  - {name: panda_link2_2, link: panda_link2, type: lozenge, corners: [[0.031422824, 0.058361147, 0.033667562], [-0.030232902, 0.060212932, 0.033035271], [-0.034852068, -0.115771643, -0.031946685], [0.026803658, -0.117623427, -0.031314393]], radius: 0.029869}
  - {name: panda_link3, link: panda_link3, type: capsule, a: [0.001239, 0.000941, -0.081463], b: [0.082921, 0.042547, 0.000422], radius: 0.069229}
  - {name: panda_link4, link: panda_link4, type: capsule, a: [-0.081976, 0.082751, 0.000212], b: [0.000484, -0.0004, 0.042743], radius: 0.069342}
  - {name: panda_link5, link: panda_link5, type: capsule, a: [0.000072, 0.010365, -0.243826], b: [-0.000006, 0.063856, 0.002986], radius: 0.067289}
  - {name: panda_link6_1, link: panda_link6, type: capsule, a: [0.008996, -0.003731, 0.008009], b: [0.011403, -0.010037, 0.01197], radius: 0.062124}
  - {name: panda_link6_2, link: panda_link6, type: lozenge, corners: [[0.087574286, -0.031218043, 0.000474692], [0.08104996, 0.041804487, -0.001746084], [0.040784593, 0.038503945, 0.008020996], [0.047308919, -0.034518585, 0.010241773]], radius: 0.049111}
  - {name: panda_link7_1, link: panda_link7, type: lozenge, corners: [[0.003645303, -0.034107715, 0.074542855], [0.054486519, 0.029955461, 0.08150422], [0.028980909, 0.04985444, 0.084656539], [-0.021860307, -0.014208736, 0.077695174]], radius: 0.031594}
  - {name: panda_link7_2, link: panda_link7, type: lozenge, corners: [[0.034744604, 0.079372539, 0.05592304], [0.034712145, 0.079276927, 0.09931369], [-0.047542424, -0.005209188, 0.099065992], [-0.047509966, -0.005113577, 0.055675343]], radius: 0.013993}
  - {name: panda_hand_1, link: panda_hand, type: capsule, a: [-0.000702, 0.081705, 0.043836], b: [0.000077, -0.088167, 0.041404], radius: 0.028533}
  - {name: panda_hand_2, link: panda_hand, type: capsule, a: [0.000177, -0.078804, 0.006046], b: [0, 0.077537, 0.013752], radius: 0.033596}
  - {name: panda_leftfinger_1, link: panda_leftfinger, type: lozenge, corners: [[-0.005681818, 0.025622594, 0.002325135], [-0.005002527, 0.021841466, 0.052808545], [-0.004808621, 0.00054033, 0.051210514], [-0.005487912, 0.004321458, 0.000727104]], radius: 0.005855}
  - {name: panda_leftfinger_2, link: panda_leftfinger, type: lozenge, corners: [[0.004808621, 0.00054033, 0.051210514], [0.005487912, 0.004321458, 0.000727104], [0.005681818, 0.025622594, 0.002325135], [0.005002527, 0.021841466, 0.052808545]], radius: 0.005855}
  - {name: panda_rightfinger_1, link: panda_rightfinger, type: lozenge, corners: [[-0.005487912, -0.004321458, 0.000727104], [-0.004808621, -0.00054033, 0.051210514], [-0.005002527, -0.021841466, 0.052808545], [-0.005681818, -0.025622594, 0.002325135]], radius: 0.005855}
  - {name: panda_rightfinger_2, link: panda_rightfinger, type: lozenge, corners: [[0.005482367, -0.004193495, 0.000871117], [0.004963539, -0.000699725, 0.051519813], [0.005122143, -0.022072056, 0.052995711], [0.005640971, -0.025565825, 0.002347015]], radius: 0.005837}

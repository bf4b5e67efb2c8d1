# Hand-written fuzz seed for justin19: every volume type and option of the format (docs/collision.md).
# tetra.stl and robot.srdf are written by the fuzz target beside this file.
robot: justin19.urdf
reporting: {d0: 0.10, z2: 0.13, margin: 0.02, max_pairs: 35}
volumes:
  - {name: floor, link: "@root", type: halfspace, origin: {xyz: [0, 0, -0.01]}}
  - {name: torso, link: torso_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: torso_link_3}, radius: 0.165}
  - {name: head, link: head, type: sphere, center: [0, 0, 0.1], radius: 0.12}
  - {name: l_upper, link: left_arm_link_2, type: capsule, length: 0.3, radius: 0.07, origin: {xyz: [0, 0, 0.1], rpy: [0, 1.5708, 0]}}
  - {name: l_hand, link: left_hand, type: swept_triangle, vertices: [[0, 0, 0], [0.05, 0, 0.1], [-0.05, 0, 0.1]], radius: 0.03}
  - {name: l_palm, link: left_hand, type: lozenge, corners: [[-0.04, -0.02, 0.05], [0.04, -0.02, 0.05], [0.04, 0.02, 0.05], [-0.04, 0.02, 0.05]], radius: 0.01}
  - {name: r_hand, link: right_hand, type: box, size: [0.1, 0.08, 0.15]}
  - {name: r_forearm, link: right_arm_link_5, type: cylinder, radius: 0.06, length: 0.2}
  - {name: r_wrist, link: right_arm_link_6, type: convex, vertices: [[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0], [0, 0, 0.05], [0.03, 0.03, 0.03]]}
  - {name: l_tool, link: left_tcp, type: convex, mesh: tetra.stl, scale: [1, 2, 1]}
disable_collisions:
  - [head, torso_link_3]
  - {link1: left_hand, link2: right_hand}
srdf: robot.srdf

# Default collision model of justin19 at the scale of the paper's Fig. 4 (Dietrich et al. 2012):
# 28 volumes = left arm 8, right arm 8, mobile base 5, torso 4, head 2, floor 1.
# Spheres, capsules ("rounded cylinders") and swept-sphere triangles only, so every distance
# is closed form and the query never allocates. Capsule end points follow the URDF's kinematics
# ({origin_of: LINK} = that link's origin in this volume's link frame), so the volumes span the
# links between joint centres whatever the link lengths are. Format: docs/collision.md.
robot: justin19.urdf
reporting: {d0: 0.10, z2: 0.13, margin: 0.02, max_pairs: 35}
volumes:
  # --- mobile base (coarse, on the URDF root link) -------------------------------------------
  - {name: base_body, link: "@root", type: swept_triangle, vertices: [[0.25, 0.0, 0.30], [-0.25, 0.25, 0.30], [-0.25, -0.25, 0.30]], radius: 0.20}
  - {name: base_wheel_fl, link: "@root", type: sphere, center: [0.30, 0.28, 0.12], radius: 0.12}
  - {name: base_wheel_fr, link: "@root", type: sphere, center: [0.30, -0.28, 0.12], radius: 0.12}
  - {name: base_wheel_rl, link: "@root", type: sphere, center: [-0.30, 0.28, 0.12], radius: 0.12}
  - {name: base_wheel_rr, link: "@root", type: sphere, center: [-0.30, -0.28, 0.12], radius: 0.12}
  # --- torso (coarse) ------------------------------------------------------------------------
  - {name: torso_1, link: torso_link_1, type: capsule, a: [0, 0, 0], b: {origin_of: torso_link_2}, radius: 0.13}
  - {name: torso_2, link: torso_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: torso_link_3}, radius: 0.12}
  - {name: torso_3, link: torso_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_1}, radius: 0.11}
  - name: chest
    link: torso_link_3
    type: swept_triangle
    vertices: [{origin_of: left_arm_link_1}, {origin_of: right_arm_link_1}, [0, 0, 0]]
    radius: 0.10
  # --- head ----------------------------------------------------------------------------------
  - {name: head, link: head, type: sphere, center: [0, 0, 0.08], radius: 0.12}
  - {name: face, link: head, type: capsule, a: [0.06, 0.05, 0.06], b: [0.06, -0.05, 0.06], radius: 0.06}
  # --- left arm (fine: one volume per link + hand) -----------------------------------------
  - {name: left_arm_1, link: left_arm_link_1, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_2}, radius: 0.08}
  - {name: left_arm_2, link: left_arm_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_3}, radius: 0.075}
  - {name: left_arm_3, link: left_arm_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_4}, radius: 0.07}
  - {name: left_arm_4, link: left_arm_link_4, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_5}, radius: 0.065}
  - {name: left_arm_5, link: left_arm_link_5, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_6}, radius: 0.06}
  - {name: left_arm_6, link: left_arm_link_6, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_7}, radius: 0.055}
  - {name: left_arm_7, link: left_arm_link_7, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand}, radius: 0.05}
  - {name: left_hand, link: left_hand, type: capsule, a: [0, 0, 0], b: {origin_of: left_tcp}, radius: 0.05}
  # --- right arm -----------------------------------------------------------------------------
  - {name: right_arm_1, link: right_arm_link_1, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_2}, radius: 0.08}
  - {name: right_arm_2, link: right_arm_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_3}, radius: 0.075}
  - {name: right_arm_3, link: right_arm_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_4}, radius: 0.07}
  - {name: right_arm_4, link: right_arm_link_4, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_5}, radius: 0.065}
  - {name: right_arm_5, link: right_arm_link_5, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_6}, radius: 0.06}
  - {name: right_arm_6, link: right_arm_link_6, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_7}, radius: 0.055}
  - {name: right_arm_7, link: right_arm_link_7, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand}, radius: 0.05}
  - {name: right_hand, link: right_hand, type: capsule, a: [0, 0, 0], b: {origin_of: right_tcp}, radius: 0.05}
  # --- floor (top face at the root's z = 0) ----------------------------------------------
  - {name: floor, link: "@root", type: halfspace}
disable_collisions:
  # the base, the floor and the lower torso never meet
  - ["@root", torso_link_2]

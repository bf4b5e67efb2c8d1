# Default collision model of justin19 (Dietrich et al. 2012, Fig. 4 scale). Format: docs/collision.md.
# Spheres, capsules ("rounded cylinders") and swept-sphere triangles only: every distance is closed
# form and the query never allocates.
#
# Every volume ENCLOSES the <collision> primitive(s) of its link in justin19.urdf (checked by test
# CollisionModel.DefaultRobotEnclosesUrdfGeometry: box corners, cylinder rims and sphere surfaces of
# the URDF lie inside the volumes of the same body). Sizes: the smallest enclosing SSV, rounded up
# to the next 5 mm (arm radii: URDF radius + 5..10 mm). Capsule end points follow the URDF's
# kinematics ({origin_of: LINK} = that link's origin in this volume's link frame).
#
# 27 volumes: left arm 8, right arm 8, base 4, torso 4, head 2, floor 1.
# The base is a 0.5 x 0.5 x 0.4 m box (z 0.1..0.5) with four r = 0.1 m wheels at its bottom
# corners. A single SSV around a box that thick bulges 0.2 m sideways (hanging arms would sit
# inside it), so the base is two stacked "rounded rectangles" (2 swept triangles each): the upper
# slab z 0.3..0.5 (core z = 0.4, r = 0.1), the lower slab z 0..0.3 (core z = 0.15, r = 0.15),
# which also encloses the four wheels (centre 0.05 below the core corner, 0.05 + 0.1 <= 0.15).
robot: justin19.urdf
reporting: {d0: 0.10, z2: 0.13, margin: 0.06, max_pairs: 64}   # margin: the closest approach within the controller's maximum contact age (2 states at 1 ms at the URDF velocity limits); 64 pairs (the message capacity): the controller keeps its max_pairs closest at q_k (docs/collision.md "Report reach")
volumes:
  # --- mobile base (URDF root, fixed to the world) --------------------------------------------
  - {name: base_top_1, link: "@root", type: swept_triangle, vertices: [[0.25, 0.25, 0.40], [-0.25, 0.25, 0.40], [-0.25, -0.25, 0.40]], radius: 0.10}
  - {name: base_top_2, link: "@root", type: swept_triangle, vertices: [[0.25, 0.25, 0.40], [-0.25, -0.25, 0.40], [0.25, -0.25, 0.40]], radius: 0.10}
  - {name: base_bottom_1, link: "@root", type: swept_triangle, vertices: [[0.25, 0.25, 0.15], [-0.25, 0.25, 0.15], [-0.25, -0.25, 0.15]], radius: 0.15}
  - {name: base_bottom_2, link: "@root", type: swept_triangle, vertices: [[0.25, 0.25, 0.15], [-0.25, -0.25, 0.15], [0.25, -0.25, 0.15]], radius: 0.15}
  # --- torso (coarse; vertical capsules around the URDF boxes / cylinder) ----------------------
  # torso_link_1: cylinder r 0.12, z 0..0.15
  - {name: torso_1, link: torso_link_1, type: capsule, a: [0, 0, 0], b: {origin_of: torso_link_2}, radius: 0.125}
  # torso_link_2: box 0.20 x 0.26, z 0..0.30 (half diagonal 0.164)
  - {name: torso_2, link: torso_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: torso_link_3}, radius: 0.165}
  # torso_link_3: abdomen box 0.22 x 0.26, z 0.06..0.26 (half diagonal 0.170)
  - {name: abdomen, link: torso_link_3, type: capsule, a: [0, 0, 0.06], b: [0, 0, 0.26], radius: 0.175}
  # torso_link_3: thorax box 0.26 x 0.32, z 0.25..0.45 (half diagonal 0.206)
  - {name: thorax, link: torso_link_3, type: capsule, a: [0, 0, 0.25], b: [0, 0, 0.45], radius: 0.21}
  # --- head ----------------------------------------------------------------------------------
  # neck_link_1: cylinder r 0.04, z 0..0.08
  - {name: neck, link: neck_link_1, type: capsule, a: [0, 0, 0], b: {origin_of: head}, radius: 0.045}
  # head: sphere r 0.11 at (0.02, 0, 0.12)
  - {name: head, link: head, type: sphere, center: [0.02, 0, 0.12], radius: 0.115}
  # --- left arm (one volume per link + hand) ---------------------------------------------------
  # links 1-4: cylinders r 0.07/0.07/0.065/0.06 between the joint centres; link 5: r 0.055 z 0..0.13
  - {name: left_arm_1, link: left_arm_link_1, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_2}, radius: 0.08}
  - {name: left_arm_2, link: left_arm_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_3}, radius: 0.075}
  - {name: left_arm_3, link: left_arm_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_4}, radius: 0.07}
  - {name: left_arm_4, link: left_arm_link_4, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_5}, radius: 0.065}
  - {name: left_arm_5, link: left_arm_link_5, type: capsule, a: [0, 0, 0], b: {origin_of: left_arm_link_6}, radius: 0.06}
  # link 6: sphere r 0.065 at the wrist point (links 6 and 7 share their origin)
  - {name: left_arm_6, link: left_arm_link_6, type: sphere, center: [0, 0, 0], radius: 0.07}
  # link 7: cylinder r 0.04, z 0.04..0.078 (flange)
  - {name: left_arm_7, link: left_arm_link_7, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand}, radius: 0.045}
  # hand: box 0.06 x 0.10, z 0..0.20 of the flange frame (half diagonal of the section 0.0583)
  - {name: left_hand, link: left_hand, type: capsule, a: [0, 0, 0], b: [0, 0, 0.20], radius: 0.06}
  # --- right arm (mirror) ----------------------------------------------------------------------
  - {name: right_arm_1, link: right_arm_link_1, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_2}, radius: 0.08}
  - {name: right_arm_2, link: right_arm_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_3}, radius: 0.075}
  - {name: right_arm_3, link: right_arm_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_4}, radius: 0.07}
  - {name: right_arm_4, link: right_arm_link_4, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_5}, radius: 0.065}
  - {name: right_arm_5, link: right_arm_link_5, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_6}, radius: 0.06}
  - {name: right_arm_6, link: right_arm_link_6, type: sphere, center: [0, 0, 0], radius: 0.07}
  - {name: right_arm_7, link: right_arm_link_7, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand}, radius: 0.045}
  - {name: right_hand, link: right_hand, type: capsule, a: [0, 0, 0], b: [0, 0, 0.20], radius: 0.06}
  # --- floor: z <= 0 of the root frame (the URDF's base frame is on the floor; wheels touch it) --
  - {name: floor, link: "@root", type: halfspace}
disable_collisions:
  # The lower torso's capsule cap dips 1.5 cm into the base's upper slab at every q (torso_link_1
  # is only 0.15 m tall); the base and floor cannot meet torso_link_2 otherwise.
  - ["@root", torso_link_2]
  # The head sits on the 2-DOF neck above the chest; the neck's limits keep it clear of the chest
  # (URDF geometry: >= 1.3 cm at full tilt), while the enclosing volumes overlap.
  - [head, torso_link_3]
  # Wrist: joints 6 and 7 share the wrist point, so link 5's capsule (ending there) always overlaps
  # link 7 and the hand's proximal cap.
  - [left_arm_link_5, left_arm_link_7]
  - [left_arm_link_5, left_hand]
  - [right_arm_link_5, right_arm_link_7]
  - [right_arm_link_5, right_hand]
  # Distances fixed by the kinematics (each volume is symmetric about the joint axis between
  # them, so the distance never changes with q and its gradient is zero): link 4 - wrist sphere
  # (0.055 m), arm link 1 - neck (0.043 m), left - right arm link 1 (0.16 m).
  - [left_arm_link_4, left_arm_link_6]
  - [right_arm_link_4, right_arm_link_6]
  - [left_arm_link_1, neck_link_1]
  - [right_arm_link_1, neck_link_1]
  - [left_arm_link_1, right_arm_link_1]
  # Segments two joints apart around the LWR's spherical shoulder, elbow and wrist meet at a
  # joint centre: within the joint limits (joints 2, 4, 6 at most 120 deg) they cannot collide,
  # but their volumes come within 5-12 cm in ordinary postures, where they would only lock the
  # arm's own joints against itself.
  - [left_arm_link_1, left_arm_link_3]
  - [left_arm_link_2, left_arm_link_4]
  - [left_arm_link_3, left_arm_link_5]
  - [left_arm_link_4, left_arm_link_7]
  - [left_arm_link_4, left_hand]
  - [right_arm_link_1, right_arm_link_3]
  - [right_arm_link_2, right_arm_link_4]
  - [right_arm_link_3, right_arm_link_5]
  - [right_arm_link_4, right_arm_link_7]
  - [right_arm_link_4, right_hand]

# Collision model of justin_hands (51 DOF): justin19's model with articulated hands, for the
# scale curve (1000+ checked pairs). Generated from justin19.collision.yaml (same body volumes;
# each rigid-hand capsule replaced by a 2-triangle palm and 4 x 4 finger volumes). Format: docs/collision.md.
# Spheres, capsules ("rounded cylinders") and swept-sphere triangles only: every distance is closed
# form and the query never allocates.
#
# Every volume ENCLOSES the <collision> primitive(s) of its link in justin_hands.urdf (checked by test
# CollisionModel.DefaultRobotEnclosesUrdfGeometry: box corners, cylinder rims and sphere surfaces of
# the URDF lie inside the volumes of the same body). Sizes: the smallest enclosing SSV, rounded up
# to the next 5 mm (arm radii: URDF radius + 5..10 mm). Capsule end points follow the URDF's
# kinematics ({origin_of: LINK} = that link's origin in this volume's link frame).
#
# 61 volumes: per arm 7 links + palm 2 + fingers 16, base 4, torso 4, head 2, floor 1.
# The base is a 0.5 x 0.5 x 0.4 m box (z 0.1..0.5) with four r = 0.1 m wheels at its bottom
# corners. A single SSV around a box that thick bulges 0.2 m sideways (hanging arms would sit
# inside it), so the base is two stacked "rounded rectangles" (2 swept triangles each): the upper
# slab z 0.3..0.5 (core z = 0.4, r = 0.1), the lower slab z 0..0.3 (core z = 0.15, r = 0.15),
# which also encloses the four wheels (centre 0.05 below the core corner, 0.05 + 0.1 <= 0.15).
robot: justin_hands.urdf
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
  # left palm: box 0.05 x 0.10 x 0.10 (z 0..0.10): a rounded rectangle in the y-z plane, r = half thickness
  - {name: left_palm_1, link: left_hand, type: swept_triangle, vertices: [[0, -0.05, 0], [0, 0.05, 0], [0, 0.05, 0.10]], radius: 0.025}
  - {name: left_palm_2, link: left_hand, type: swept_triangle, vertices: [[0, -0.05, 0], [0, 0.05, 0.10], [0, -0.05, 0.10]], radius: 0.025}
  # left fingers: knuckle sphere r 0.012 (link 1), cylinders r 0.010 / 0.009 / 0.008 (links 2-4), +1 mm
  - {name: left_thumb_1, link: left_hand_finger_thumb_link_1, type: sphere, center: [0, 0, 0], radius: 0.013}
  - {name: left_thumb_2, link: left_hand_finger_thumb_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand_finger_thumb_link_3}, radius: 0.011}
  - {name: left_thumb_3, link: left_hand_finger_thumb_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand_finger_thumb_link_4}, radius: 0.010}
  - {name: left_thumb_4, link: left_hand_finger_thumb_link_4, type: capsule, a: [0, 0, 0], b: [0, 0, 0.025], radius: 0.009}
  - {name: left_index_1, link: left_hand_finger_index_link_1, type: sphere, center: [0, 0, 0], radius: 0.013}
  - {name: left_index_2, link: left_hand_finger_index_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand_finger_index_link_3}, radius: 0.011}
  - {name: left_index_3, link: left_hand_finger_index_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand_finger_index_link_4}, radius: 0.010}
  - {name: left_index_4, link: left_hand_finger_index_link_4, type: capsule, a: [0, 0, 0], b: [0, 0, 0.025], radius: 0.009}
  - {name: left_middle_1, link: left_hand_finger_middle_link_1, type: sphere, center: [0, 0, 0], radius: 0.013}
  - {name: left_middle_2, link: left_hand_finger_middle_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand_finger_middle_link_3}, radius: 0.011}
  - {name: left_middle_3, link: left_hand_finger_middle_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand_finger_middle_link_4}, radius: 0.010}
  - {name: left_middle_4, link: left_hand_finger_middle_link_4, type: capsule, a: [0, 0, 0], b: [0, 0, 0.025], radius: 0.009}
  - {name: left_ring_1, link: left_hand_finger_ring_link_1, type: sphere, center: [0, 0, 0], radius: 0.013}
  - {name: left_ring_2, link: left_hand_finger_ring_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand_finger_ring_link_3}, radius: 0.011}
  - {name: left_ring_3, link: left_hand_finger_ring_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: left_hand_finger_ring_link_4}, radius: 0.010}
  - {name: left_ring_4, link: left_hand_finger_ring_link_4, type: capsule, a: [0, 0, 0], b: [0, 0, 0.025], radius: 0.009}
  # --- right arm (mirror) ----------------------------------------------------------------------
  - {name: right_arm_1, link: right_arm_link_1, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_2}, radius: 0.08}
  - {name: right_arm_2, link: right_arm_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_3}, radius: 0.075}
  - {name: right_arm_3, link: right_arm_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_4}, radius: 0.07}
  - {name: right_arm_4, link: right_arm_link_4, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_5}, radius: 0.065}
  - {name: right_arm_5, link: right_arm_link_5, type: capsule, a: [0, 0, 0], b: {origin_of: right_arm_link_6}, radius: 0.06}
  - {name: right_arm_6, link: right_arm_link_6, type: sphere, center: [0, 0, 0], radius: 0.07}
  - {name: right_arm_7, link: right_arm_link_7, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand}, radius: 0.045}
  # right palm: box 0.05 x 0.10 x 0.10 (z 0..0.10): a rounded rectangle in the y-z plane, r = half thickness
  - {name: right_palm_1, link: right_hand, type: swept_triangle, vertices: [[0, -0.05, 0], [0, 0.05, 0], [0, 0.05, 0.10]], radius: 0.025}
  - {name: right_palm_2, link: right_hand, type: swept_triangle, vertices: [[0, -0.05, 0], [0, 0.05, 0.10], [0, -0.05, 0.10]], radius: 0.025}
  # right fingers: knuckle sphere r 0.012 (link 1), cylinders r 0.010 / 0.009 / 0.008 (links 2-4), +1 mm
  - {name: right_thumb_1, link: right_hand_finger_thumb_link_1, type: sphere, center: [0, 0, 0], radius: 0.013}
  - {name: right_thumb_2, link: right_hand_finger_thumb_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand_finger_thumb_link_3}, radius: 0.011}
  - {name: right_thumb_3, link: right_hand_finger_thumb_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand_finger_thumb_link_4}, radius: 0.010}
  - {name: right_thumb_4, link: right_hand_finger_thumb_link_4, type: capsule, a: [0, 0, 0], b: [0, 0, 0.025], radius: 0.009}
  - {name: right_index_1, link: right_hand_finger_index_link_1, type: sphere, center: [0, 0, 0], radius: 0.013}
  - {name: right_index_2, link: right_hand_finger_index_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand_finger_index_link_3}, radius: 0.011}
  - {name: right_index_3, link: right_hand_finger_index_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand_finger_index_link_4}, radius: 0.010}
  - {name: right_index_4, link: right_hand_finger_index_link_4, type: capsule, a: [0, 0, 0], b: [0, 0, 0.025], radius: 0.009}
  - {name: right_middle_1, link: right_hand_finger_middle_link_1, type: sphere, center: [0, 0, 0], radius: 0.013}
  - {name: right_middle_2, link: right_hand_finger_middle_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand_finger_middle_link_3}, radius: 0.011}
  - {name: right_middle_3, link: right_hand_finger_middle_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand_finger_middle_link_4}, radius: 0.010}
  - {name: right_middle_4, link: right_hand_finger_middle_link_4, type: capsule, a: [0, 0, 0], b: [0, 0, 0.025], radius: 0.009}
  - {name: right_ring_1, link: right_hand_finger_ring_link_1, type: sphere, center: [0, 0, 0], radius: 0.013}
  - {name: right_ring_2, link: right_hand_finger_ring_link_2, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand_finger_ring_link_3}, radius: 0.011}
  - {name: right_ring_3, link: right_hand_finger_ring_link_3, type: capsule, a: [0, 0, 0], b: {origin_of: right_hand_finger_ring_link_4}, radius: 0.010}
  - {name: right_ring_4, link: right_hand_finger_ring_link_4, type: capsule, a: [0, 0, 0], b: [0, 0, 0.025], radius: 0.009}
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
  # left hand: each knuckle (finger link 2 starts on the palm's edge) overlaps the palm
  - [left_hand, left_hand_finger_thumb_link_2]
  - [left_hand, left_hand_finger_index_link_2]
  - [left_hand, left_hand_finger_middle_link_2]
  - [left_hand, left_hand_finger_ring_link_2]
  # left hand: distances fixed by the kinematics (knuckle spheres are fixed in the hand frame;
  # link 3 starts 5 cm from its knuckle and flexes away from it; joint 7's axis passes through
  # the wrist sphere's centre)
  - [left_hand_finger_thumb_link_1, left_hand_finger_index_link_1]
  - [left_hand_finger_thumb_link_1, left_hand_finger_middle_link_1]
  - [left_hand_finger_thumb_link_1, left_hand_finger_ring_link_1]
  - [left_hand_finger_index_link_1, left_hand_finger_middle_link_1]
  - [left_hand_finger_index_link_1, left_hand_finger_ring_link_1]
  - [left_hand_finger_middle_link_1, left_hand_finger_ring_link_1]
  - [left_hand_finger_thumb_link_1, left_hand_finger_thumb_link_3]
  - [left_hand_finger_index_link_1, left_hand_finger_index_link_3]
  - [left_hand_finger_middle_link_1, left_hand_finger_middle_link_3]
  - [left_hand_finger_ring_link_1, left_hand_finger_ring_link_3]
  - [left_arm_link_6, left_hand_finger_thumb_link_1]
  - [left_arm_link_6, left_hand_finger_index_link_1]
  - [left_arm_link_6, left_hand_finger_middle_link_1]
  - [left_arm_link_6, left_hand_finger_ring_link_1]
  # right hand: each knuckle (finger link 2 starts on the palm's edge) overlaps the palm
  - [right_hand, right_hand_finger_thumb_link_2]
  - [right_hand, right_hand_finger_index_link_2]
  - [right_hand, right_hand_finger_middle_link_2]
  - [right_hand, right_hand_finger_ring_link_2]
  # right hand: distances fixed by the kinematics (knuckle spheres are fixed in the hand frame;
  # link 3 starts 5 cm from its knuckle and flexes away from it; joint 7's axis passes through
  # the wrist sphere's centre)
  - [right_hand_finger_thumb_link_1, right_hand_finger_index_link_1]
  - [right_hand_finger_thumb_link_1, right_hand_finger_middle_link_1]
  - [right_hand_finger_thumb_link_1, right_hand_finger_ring_link_1]
  - [right_hand_finger_index_link_1, right_hand_finger_middle_link_1]
  - [right_hand_finger_index_link_1, right_hand_finger_ring_link_1]
  - [right_hand_finger_middle_link_1, right_hand_finger_ring_link_1]
  - [right_hand_finger_thumb_link_1, right_hand_finger_thumb_link_3]
  - [right_hand_finger_index_link_1, right_hand_finger_index_link_3]
  - [right_hand_finger_middle_link_1, right_hand_finger_middle_link_3]
  - [right_hand_finger_ring_link_1, right_hand_finger_ring_link_3]
  - [right_arm_link_6, right_hand_finger_thumb_link_1]
  - [right_arm_link_6, right_hand_finger_index_link_1]
  - [right_arm_link_6, right_hand_finger_middle_link_1]
  - [right_arm_link_6, right_hand_finger_ring_link_1]
  # left hand: finger link 2 is closest to these at its (fixed) knuckle end whatever the joints do
  # (flexion <= 90 deg turns it away), so the distance is fixed too
  - [left_arm_link_6, left_hand_finger_thumb_link_2]
  - [left_arm_link_7, left_hand_finger_thumb_link_2]
  - [left_hand_finger_thumb_link_2, left_hand_finger_thumb_link_4]
  - [left_arm_link_6, left_hand_finger_index_link_2]
  - [left_arm_link_7, left_hand_finger_index_link_2]
  - [left_hand_finger_index_link_2, left_hand_finger_index_link_4]
  - [left_arm_link_6, left_hand_finger_middle_link_2]
  - [left_arm_link_7, left_hand_finger_middle_link_2]
  - [left_hand_finger_middle_link_2, left_hand_finger_middle_link_4]
  - [left_arm_link_6, left_hand_finger_ring_link_2]
  - [left_arm_link_7, left_hand_finger_ring_link_2]
  - [left_hand_finger_ring_link_2, left_hand_finger_ring_link_4]
  - [left_hand_finger_thumb_link_1, left_hand_finger_index_link_2]
  - [left_hand_finger_thumb_link_1, left_hand_finger_middle_link_2]
  - [left_hand_finger_thumb_link_1, left_hand_finger_ring_link_2]
  # right hand: finger link 2 is closest to these at its (fixed) knuckle end whatever the joints do
  # (flexion <= 90 deg turns it away), so the distance is fixed too
  - [right_arm_link_6, right_hand_finger_thumb_link_2]
  - [right_arm_link_7, right_hand_finger_thumb_link_2]
  - [right_hand_finger_thumb_link_2, right_hand_finger_thumb_link_4]
  - [right_arm_link_6, right_hand_finger_index_link_2]
  - [right_arm_link_7, right_hand_finger_index_link_2]
  - [right_hand_finger_index_link_2, right_hand_finger_index_link_4]
  - [right_arm_link_6, right_hand_finger_middle_link_2]
  - [right_arm_link_7, right_hand_finger_middle_link_2]
  - [right_hand_finger_middle_link_2, right_hand_finger_middle_link_4]
  - [right_arm_link_6, right_hand_finger_ring_link_2]
  - [right_arm_link_7, right_hand_finger_ring_link_2]
  - [right_hand_finger_ring_link_2, right_hand_finger_ring_link_4]
  - [right_hand_finger_thumb_link_1, right_hand_finger_index_link_2]
  - [right_hand_finger_thumb_link_1, right_hand_finger_middle_link_2]
  - [right_hand_finger_thumb_link_1, right_hand_finger_ring_link_2]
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

# Test collision model for the Franka Panda (third-party URDF): capsules approximating the
# URDF's cylinder+sphere pairs, a swept triangle on the hand, and a floor half-space.
robot: ../../../../../shared/robots/panda/panda_collision.urdf
reporting: {d0: 0.10, z2: 0.13, margin: 0.02, max_pairs: 35}
volumes:
  - {name: base, link: panda_link0, type: capsule, a: [-0.09, 0, 0.06], b: [0.0, 0, 0.06], radius: 0.06}
  - {name: link1, link: panda_link1, type: capsule, a: [0, 0, -0.283], b: [0, 0, -0.05], radius: 0.06}
  - {name: link2, link: panda_link2, type: capsule, a: [0, 0, -0.06], b: [0, 0, 0.06], radius: 0.06}
  - {name: link3, link: panda_link3, type: capsule, a: [0, 0, -0.22], b: [0, 0, -0.07], radius: 0.06}
  - {name: link4, link: panda_link4, type: capsule, a: [0, 0, -0.06], b: [0, 0, 0.06], radius: 0.06}
  - {name: link5a, link: panda_link5, type: capsule, a: [0, 0, -0.31], b: [0, 0, -0.21], radius: 0.06}
  - {name: link5b, link: panda_link5, type: capsule, a: [0, 0.08, -0.2], b: [0, 0.08, -0.06], radius: 0.025}
  - {name: link6, link: panda_link6, type: capsule, a: [0, 0, -0.07], b: [0, 0, 0.01], radius: 0.05}
  - {name: link7, link: panda_link7, type: sphere, center: [0, 0, 0.04], radius: 0.05}
  - name: hand
    link: panda_hand
    type: swept_triangle
    vertices: [[0, -0.09, 0.03], [0, 0.09, 0.03], [0, 0, 0.09]]
    radius: 0.025
  - {name: floor, link: panda_link0, type: halfspace, origin: {xyz: [0, 0, -0.001]}}
disable_collisions:
  - [panda_link0, panda_link2]

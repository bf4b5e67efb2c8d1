volumes:
  - {name: l_upper, link: left_arm_link_1, type: capsule, length: 0.3, radius: 070., origin: {xyz: [0, 0, 0.1]}}
  - {name: r_forearm, link: right_arm_link_4, type: cylinder, radius: 0.06, length: 5.2}

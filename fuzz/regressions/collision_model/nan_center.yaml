volumes:
  - {name: a, link: left_hand, type: sphere, center: [.nan, 0, 0], radius: 0.05}
  - {name: b, link: right_hand, type: sphere, radius: 0.05}

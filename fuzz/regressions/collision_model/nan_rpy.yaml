volumes:
  - {name: a, link: left_hand, type: sphere, radius: 0.05}
  - {name: b, link: right_hand, type: box, size: [0.1, 0.1, 0.1], origin: {rpy: [.nan, 0, 0]}}

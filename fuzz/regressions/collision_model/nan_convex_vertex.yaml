volumes:
  - {name: a, link: left_hand, type: convex, vertices: [[0,0,0],[1,0,0],[0,1,0],[0,0,.nan]]}
  - {name: b, link: right_hand, type: sphere, radius: 0.05}

# A scene naming an obstacle file with a bad field (bad.obstacles.yaml: speed 0).
name: obstacle_bad
robot: {collision: ../../../../config/robots/justin19.collision.yaml}
obstacles: bad.obstacles.yaml
task:
  link: right_tcp
  waypoints:
    - {offset: [0.0, 0.0, 0.0], duration: 1.0}

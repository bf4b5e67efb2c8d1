# A scene naming an obstacle file that does not exist.
name: obstacle_missing
robot: {collision: ../../../../config/robots/justin19.collision.yaml}
obstacles: no_such.obstacles.yaml
task:
  link: right_tcp
  waypoints:
    - {offset: [0.0, 0.0, 0.0], duration: 1.0}

# The obstacle scene, but the sphere crosses the right TCP's height (touch.obstacles.yaml) and the
# controller barely repels obstacles (obstacle_touch.controller.yaml): the sphere runs into the
# arm, the demo must fail.
name: obstacle_touch
duration: 5.0
start_delay: 0.5
robot: {collision: ../../../../config/robots/justin19.collision.yaml}
controller: obstacle_touch.controller.yaml
obstacles: touch.obstacles.yaml
q0: [0, 0, 0,
     -0.60, 1.40, -0.65, 1.55, 0.85, -0.95, 0.25,
     0.60, 1.40, 0.65, 1.55, -0.85, -0.95, -0.25,
     0, 0]
task:
  link: right_tcp
  waypoints:
    - {offset: [0.0, 0.0, 0.0], duration: 1.0}

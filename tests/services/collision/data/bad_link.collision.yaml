robot: ../../../../../shared/robots/panda/panda_collision.urdf
volumes:
  - {name: ok, link: panda_link1, type: sphere, radius: 0.05}
  - {name: typo, link: panda_link99, type: sphere, radius: 0.05}

# tauguard in separate containers on one DDS domain (docs/containers.md).
#
#   docker compose -f docker/compose.yml up --build        # sim_bridge, collision_server, controller, monitor
#   docker compose -f docker/compose.yml logs -f monitor
#   docker compose -f docker/compose.yml down
# With robot_bridge instead of sim_bridge: add -f docker/compose.robot.yml (docs/containers.md).
#
# Every process is its own container with its own DomainParticipant. DDS runs over UDP on the
# `dds` bridge network only: the participant profile tauguard_network of config/dds_profiles.xml
# has no shared-memory transport, the containers share no IPC namespace and no /dev/shm, and
# because each container has its own network interfaces Fast DDS sees a different host in each
# (so it does not try data sharing either). Do not switch to `network_mode: host` without
# reading docs/containers.md first.
#
# The DDS profiles and the robot configuration are mounted read-only from ../config; edit them on
# the host and restart. Paths below are relative to this file.
name: tauguard

x-tauguard: &tauguard
  environment: &tauguard-env
    TAUGUARD_DOMAIN_ID: "${TAUGUARD_DOMAIN_ID:-0}"
    TAUGUARD_DDS_PROFILES: /etc/tauguard/dds_profiles.xml
    TAUGUARD_PARTICIPANT_PROFILE: tauguard_network
    TAUGUARD_CONFIG_DIR: /etc/tauguard
    TAUGUARD_LOG_LEVEL: "${TAUGUARD_LOG_LEVEL:-info}"
  networks: [dds]
  init: true            # forwards SIGTERM on `docker compose down`: the processes stop cleanly
  restart: "no"
  read_only: true       # nothing is written except the monitor's output volume
  tmpfs: [/tmp]
  security_opt: ["no-new-privileges:true"]
  cap_drop: [ALL]

services:
  collision_server:
    <<: *tauguard
    build: {context: .., dockerfile: docker/collision_server.Dockerfile}
    image: tauguard/collision_server:latest
    command: ["--robot", "/etc/tauguard/robots/justin19.collision.yaml"]
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - ../config/robots:/etc/tauguard/robots:ro

  controller:
    <<: *tauguard
    build: {context: .., dockerfile: docker/controller.Dockerfile}
    image: tauguard/controller:latest
    # The paper's Experiment #2 scene; without --scene the Cartesian target comes from task_target.
    command: ["--robot", "/etc/tauguard/robots/justin19.urdf", "--scene", "/etc/tauguard/scenes/exp2.yaml"]
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - ../config/robots:/etc/tauguard/robots:ro
      - ../config/controller.yaml:/etc/tauguard/controller.yaml:ro
      - ../config/scenes:/etc/tauguard/scenes:ro

  monitor:
    <<: *tauguard
    build: {context: .., dockerfile: docker/monitor.Dockerfile}
    image: tauguard/monitor:latest
    command: ["--csv", "/var/lib/tauguard/monitor_status.csv"]
    tty: true             # the live table redraws in place in `docker compose up` / `attach`
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - monitor-data:/var/lib/tauguard

  sim_bridge:
    <<: *tauguard
    build: {context: .., dockerfile: docker/sim_bridge.Dockerfile}
    image: tauguard/sim_bridge:latest
    # q0: the home posture of config/robots/README.md (= q0 of config/scenes/exp2.yaml).
    # The bridge starts its 1 kHz loop once the collision server, the controller and the monitor
    # read joint_state (--wait-subscribers 3).
    command:
      - "--robot"
      - "/etc/tauguard/robots/justin19.urdf"
      - "--collision-model"
      - "/etc/tauguard/robots/justin19.collision.yaml"
      - "--config"
      - "/etc/tauguard/bridge.yaml"
      - "--q0"
      - "0,0,0,-0.60,1.40,-0.65,1.55,0.85,-0.95,0.25,0.60,1.40,0.65,1.55,-0.85,-0.95,-0.25,0,0"
      - "--wait-subscribers"
      - "3"
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - ../config/robots:/etc/tauguard/robots:ro
      - ../config/bridge.yaml:/etc/tauguard/bridge.yaml:ro
    depends_on: [collision_server, controller, monitor]

networks:
  dds:
    driver: bridge

volumes:
  monitor-data:

# tauguard in separate containers on one DDS domain, DDS Security on (docs/containers.md).
#
#   scripts/make_security.sh ~/tauguard-security      # once: the credentials, outside any image
#   sudo scripts/container_credentials.sh ~/tauguard-security ~/tauguard-security-containers
#   export TAUGUARD_SECURITY=~/tauguard-security-containers   # the containers' own copy
#   docker compose -f docker/compose.yml up --build    # or: podman-compose -f docker/compose.yml up
#   docker compose -f docker/compose.yml down
# With robot_bridge instead of sim_bridge: docker/compose.robot.yml (docs/containers.md).
#
# Every process is its own container with its own DomainParticipant. DDS runs over UDP on the
# `dds` bridge network only: the participant profile tauguard_network of config/dds_profiles.xml
# has no shared-memory transport, the containers share no IPC namespace and no /dev/shm, and
# because each container has its own network interfaces Fast DDS sees a different host in each
# (so it does not try data sharing either).
#
# Security: each container sees only the public trust anchors (identity_ca.pem,
# permissions_ca.pem, governance.p7s) and its own identity folder (cert.pem, key.pem,
# permissions.p7s), read-only; never private/ (the CA keys). The files must be readable by the
# images' user, uid 10001: scripts/container_credentials.sh makes that copy (docs/containers.md).
#
# The DDS profiles and the robot configuration are mounted read-only from ../config; edit them on
# the host and restart. Paths below are relative to this file.
name: tauguard

x-tauguard: &tauguard
  environment:
    TAUGUARD_DOMAIN_ID: "${TAUGUARD_DOMAIN_ID:-0}"
    TAUGUARD_DDS_PROFILES: /etc/tauguard/dds_profiles.xml
    TAUGUARD_PARTICIPANT_PROFILE: tauguard_network
    TAUGUARD_CONFIG_DIR: /etc/tauguard
    TAUGUARD_SECURITY_DIR: /etc/tauguard/security
    TAUGUARD_LOG_LEVEL: "${TAUGUARD_LOG_LEVEL:-info}"
  networks: [dds]
  init: true            # forwards SIGTERM on `down`: the processes stop cleanly
  restart: "no"
  read_only: true       # nothing is written except the monitor's output volume
  tmpfs: [/tmp]
  security_opt: ["no-new-privileges:true"]
  cap_drop: [ALL]
  stop_grace_period: 30s
  # Within the host's hard limits (some sandboxes refuse podman's default of nofile 1048576).
  ulimits: {nofile: 4096, nproc: 4096}

services:
  collision_server:
    <<: *tauguard
    build: {context: .., dockerfile: docker/Dockerfile, target: collision_server}
    image: tauguard/collision_server:${TAUGUARD_TAG:-latest}
    command: ["--robot", "/etc/tauguard/robots/justin19.collision.yaml"]
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - ../config/robots:/etc/tauguard/robots:ro
      - ${TAUGUARD_SECURITY:?TAUGUARD_SECURITY must name the containers copy of the credentials (scripts/container_credentials.sh)}/identity_ca.pem:/etc/tauguard/security/identity_ca.pem:ro
      - ${TAUGUARD_SECURITY}/permissions_ca.pem:/etc/tauguard/security/permissions_ca.pem:ro
      - ${TAUGUARD_SECURITY}/governance.p7s:/etc/tauguard/security/governance.p7s:ro
      - ${TAUGUARD_SECURITY}/collision_server:/etc/tauguard/security/collision_server:ro

  controller:
    <<: *tauguard
    build: {context: .., dockerfile: docker/Dockerfile, target: controller}
    image: tauguard/controller:${TAUGUARD_TAG:-latest}
    # The paper's Experiment #2 scene; without --scene the Cartesian target comes from task_target.
    # A string, not a list, where compose.test.yml overrides it: podman-compose 1.0.3 appends
    # an override's list to the base's (docker compose replaces it); strings are replaced.
    command: "--robot /etc/tauguard/robots/justin19.urdf --scene /etc/tauguard/scenes/exp2.yaml"
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - ../config/robots:/etc/tauguard/robots:ro
      - ../config/controller.yaml:/etc/tauguard/controller.yaml:ro
      - ../config/scenes:/etc/tauguard/scenes:ro
      - ${TAUGUARD_SECURITY:?TAUGUARD_SECURITY must name the containers copy of the credentials (scripts/container_credentials.sh)}/identity_ca.pem:/etc/tauguard/security/identity_ca.pem:ro
      - ${TAUGUARD_SECURITY}/permissions_ca.pem:/etc/tauguard/security/permissions_ca.pem:ro
      - ${TAUGUARD_SECURITY}/governance.p7s:/etc/tauguard/security/governance.p7s:ro
      - ${TAUGUARD_SECURITY}/controller:/etc/tauguard/security/controller:ro

  monitor:
    <<: *tauguard
    build: {context: .., dockerfile: docker/Dockerfile, target: monitor}
    image: tauguard/monitor:${TAUGUARD_TAG:-latest}
    # --expect: a process that has not reported within 30 s means a stalled DDS Security
    # handshake with it: the monitor makes its participant anew (docs/security.md, Limits). The
    # bridge does the same for its own readers (--wait-subscribers).
    command: "--csv /var/lib/tauguard/monitor_status.csv --expect collision_server,controller"   # a string: see controller
    tty: true             # the live table redraws in place in `up` / `attach`
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - monitor-data:/var/lib/tauguard
      - ${TAUGUARD_SECURITY:?TAUGUARD_SECURITY must name the containers copy of the credentials (scripts/container_credentials.sh)}/identity_ca.pem:/etc/tauguard/security/identity_ca.pem:ro
      - ${TAUGUARD_SECURITY}/permissions_ca.pem:/etc/tauguard/security/permissions_ca.pem:ro
      - ${TAUGUARD_SECURITY}/governance.p7s:/etc/tauguard/security/governance.p7s:ro
      - ${TAUGUARD_SECURITY}/monitor:/etc/tauguard/security/monitor:ro

  sim_bridge:
    <<: *tauguard
    build: {context: .., dockerfile: docker/Dockerfile, target: sim_bridge}
    image: tauguard/sim_bridge:${TAUGUARD_TAG:-latest}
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
      - ${TAUGUARD_SECURITY:?TAUGUARD_SECURITY must name the containers copy of the credentials (scripts/container_credentials.sh)}/identity_ca.pem:/etc/tauguard/security/identity_ca.pem:ro
      - ${TAUGUARD_SECURITY}/permissions_ca.pem:/etc/tauguard/security/permissions_ca.pem:ro
      - ${TAUGUARD_SECURITY}/governance.p7s:/etc/tauguard/security/governance.p7s:ro
      - ${TAUGUARD_SECURITY}/sim_bridge:/etc/tauguard/security/sim_bridge:ro
    depends_on: [collision_server, controller, monitor]

networks:
  dds:
    driver: bridge
    name: "${TAUGUARD_NETWORK:-tauguard_dds}"

volumes:
  monitor-data:

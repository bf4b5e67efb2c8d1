# Override of compose.yml: robot_bridge (UDP joint-torque protocol, docs/udp_protocol.md)
# instead of sim_bridge. Controller, collision server and monitor are unchanged: they cannot
# tell which bridge runs.
#
#   # a real robot sends its state packets to UDP port 47800 of this host:
#   docker compose -f docker/compose.yml -f docker/compose.robot.yml up -d \
#     collision_server controller monitor robot_bridge
#   # no hardware: the MuJoCo UDP robot (tauguard_udp_sim_peer) in a container of its own:
#   docker compose -f docker/compose.yml -f docker/compose.robot.yml up -d \
#     collision_server controller monitor robot_bridge udp_robot
# (podman-compose 1.0.3 does not know profiles: name the services as above; see
# docs/containers.md.)

services:
  # Not started with robot_bridge (docker compose: only with --profile sim; podman-compose: not
  # named on the command line).
  sim_bridge:
    profiles: [sim]

  robot_bridge:
    environment:
      TAUGUARD_DOMAIN_ID: "${TAUGUARD_DOMAIN_ID:-0}"
      TAUGUARD_DDS_PROFILES: /etc/tauguard/dds_profiles.xml
      TAUGUARD_PARTICIPANT_PROFILE: tauguard_network
      TAUGUARD_CONFIG_DIR: /etc/tauguard
      TAUGUARD_SECURITY_DIR: /etc/tauguard/security
      TAUGUARD_LOG_LEVEL: "${TAUGUARD_LOG_LEVEL:-info}"
    networks: [dds]
    init: true
    restart: "no"
    read_only: true
    tmpfs: [/tmp]
    security_opt: ["no-new-privileges:true"]
    cap_drop: [ALL]
    stop_grace_period: 30s
    ulimits: {nofile: 4096, nproc: 4096}
    build: {context: .., dockerfile: docker/Dockerfile, target: robot_bridge}
    image: tauguard/robot_bridge:${TAUGUARD_TAG:-latest}
    # 0.0.0.0: state packets come from outside the container. Torques go back to the sender of
    # the first state packet (or to --robot-address HOST:PORT, an IPv4 address).
    command:
      - "--robot"
      - "/etc/tauguard/robots/justin19.urdf"
      - "--collision-model"
      - "/etc/tauguard/robots/justin19.collision.yaml"
      - "--config"
      - "/etc/tauguard/bridge.yaml"
      - "--udp-bind"
      - "0.0.0.0"
      - "--udp-port"
      - "47800"
      - "--udp-timeout"
      - "1.0"
      - "--wait-subscribers"
      - "3"
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - ../config/robots:/etc/tauguard/robots:ro
      - ../config/bridge.yaml:/etc/tauguard/bridge.yaml:ro
      - ${TAUGUARD_SECURITY:?TAUGUARD_SECURITY must name the containers copy of the credentials (scripts/container_credentials.sh)}/identity_ca.pem:/etc/tauguard/security/identity_ca.pem:ro
      - ${TAUGUARD_SECURITY}/permissions_ca.pem:/etc/tauguard/security/permissions_ca.pem:ro
      - ${TAUGUARD_SECURITY}/governance.p7s:/etc/tauguard/security/governance.p7s:ro
      - ${TAUGUARD_SECURITY}/robot_bridge:/etc/tauguard/security/robot_bridge:ro
    depends_on: [collision_server, controller, monitor]

  # The MuJoCo robot on the robot's side of the UDP protocol, in a container of its own on the
  # same network: it sends its state packets to robot_bridge by service name. It has no DDS
  # participant and no credentials. For a real robot, publish the bridge's port instead:
  #   ports: ["47800:47800/udp"] under robot_bridge.
  udp_robot:
    profiles: [udp-sim]
    networks: [dds]
    init: true
    restart: "no"
    read_only: true
    tmpfs: [/tmp]
    security_opt: ["no-new-privileges:true"]
    cap_drop: [ALL]
    stop_grace_period: 30s
    ulimits: {nofile: 4096, nproc: 4096}
    image: tauguard/robot_bridge:${TAUGUARD_TAG:-latest}   # it also holds tauguard_udp_sim_peer
    entrypoint: ["/opt/tauguard/bin/tauguard_udp_sim_peer"]
    command:
      - "--robot"
      - "/etc/tauguard/robots/justin19.urdf"
      - "--bind"
      - "0.0.0.0"
      - "--bridge-address"
      - "robot_bridge:47800"
      - "--q0"
      - "0,0,0,-0.60,1.40,-0.65,1.55,0.85,-0.95,0.25,0.60,1.40,0.65,1.55,-0.85,-0.95,-0.25,0,0"
    volumes:
      - ../config/robots:/etc/tauguard/robots:ro
    depends_on: [robot_bridge]

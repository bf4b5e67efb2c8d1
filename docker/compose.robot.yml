# Override of compose.yml: robot_bridge (UDP joint-torque protocol, docs/udp_protocol.md)
# instead of sim_bridge. Controller, collision server and monitor are unchanged: they cannot
# tell which bridge runs.
#
#   # a real robot sends its state packets to UDP port 47800 of this host:
#   docker compose -f docker/compose.yml -f docker/compose.robot.yml up --build
#   # no hardware: the MuJoCo UDP robot (tauguard_udp_sim_peer) as the robot:
#   docker compose -f docker/compose.yml -f docker/compose.robot.yml --profile udp-sim up --build
#
# See docs/containers.md.

x-tauguard: &tauguard
  environment:
    TAUGUARD_DOMAIN_ID: "${TAUGUARD_DOMAIN_ID:-0}"
    TAUGUARD_DDS_PROFILES: /etc/tauguard/dds_profiles.xml
    TAUGUARD_PARTICIPANT_PROFILE: tauguard_network
    TAUGUARD_CONFIG_DIR: /etc/tauguard
    TAUGUARD_LOG_LEVEL: "${TAUGUARD_LOG_LEVEL:-info}"
  init: true
  restart: "no"
  read_only: true
  tmpfs: [/tmp]
  security_opt: ["no-new-privileges:true"]
  cap_drop: [ALL]

services:
  # Switched off: a service whose profile is never enabled does not start.
  sim_bridge:
    profiles: [disabled]

  robot_bridge:
    <<: *tauguard
    networks: [dds]
    build: {context: .., dockerfile: docker/robot_bridge.Dockerfile}
    image: tauguard/robot_bridge:latest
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
    ports:
      - "47800:47800/udp"
    volumes:
      - ../config/dds_profiles.xml:/etc/tauguard/dds_profiles.xml:ro
      - ../config/robots:/etc/tauguard/robots:ro
      - ../config/bridge.yaml:/etc/tauguard/bridge.yaml:ro
    depends_on: [collision_server, controller, monitor]

  # The MuJoCo robot on the robot's side of the UDP protocol. tauguard_udp_sim_peer binds to
  # 127.0.0.1, so it shares robot_bridge's network namespace (not its IPC: no shared memory)
  # and talks to it over that loopback. It has no DDS participant.
  udp_robot:
    <<: *tauguard
    profiles: [udp-sim]
    image: tauguard/robot_bridge:latest   # built above; it also holds tauguard_udp_sim_peer
    network_mode: "service:robot_bridge"
    entrypoint: ["/opt/tauguard/bin/tauguard_udp_sim_peer"]
    command:
      - "--robot"
      - "/etc/tauguard/robots/justin19.urdf"
      - "--bridge-address"
      - "127.0.0.1:47800"
      - "--q0"
      - "0,0,0,-0.60,1.40,-0.65,1.55,0.85,-0.95,0.25,0.60,1.40,0.65,1.55,-0.85,-0.95,-0.25,0,0"
    volumes:
      - ../config/robots:/etc/tauguard/robots:ro
    depends_on: [robot_bridge]

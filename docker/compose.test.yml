# Override of compose.yml for scripts/test-containers.sh: the monitor prints one JSON line a
# second (what the test reads from its log) and writes its CSV of every controller_status into
# a host folder; no tty. Everything else (images, network, security mounts) is compose.yml's.
services:
  monitor:
    command: "--json --csv /out/monitor_status.csv --expect collision_server,controller"   # strings: see compose.yml
    tty: false
    volumes:
      - ${TAUGUARD_TEST_OUT:?TAUGUARD_TEST_OUT must name the monitor's output folder}:/out
  controller:
    # controller_status every state: the test checks the distance at each of them.
    command: "--robot /etc/tauguard/robots/justin19.urdf --scene /etc/tauguard/scenes/exp2.yaml --status-every 1"
  sim_bridge:
    # The watchdog of the lossy-network test (40 cycles): on a loaded, time-shared test machine
    # (no real-time priority in the containers) a process is descheduled for several ms at times.
    volumes:
      - ../tests/apps/netns/data/bridge_lossy_network.yaml:/etc/tauguard/bridge.yaml:ro

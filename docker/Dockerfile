# syntax=docker/dockerfile:1
# tauguard's images, one Dockerfile, one build stage shared by all of them (docs/containers.md).
#
# Build from the repository root (the context must hold scripts/, config/ and the sources):
#   docker build -f docker/Dockerfile --target controller -t tauguard/controller .
# or all of them: docker compose -f docker/compose.yml build; scripts/test-containers.sh builds
# them with podman the way CI does.
#
# Targets:
#   build             Debian 12 + scripts/bootstrap.sh (the CI set-up) + the process executables
#   runtime           Debian 12 + only the shared libraries those executables load, user tauguard
#   sim_bridge, collision_server, controller, monitor, robot_bridge (+ tauguard_udp_sim_peer)
#
# The base is debian:bookworm; where no registry is reachable, make it locally
# (docs/containers.md): mmdebstrap --variant=minbase bookworm - | podman import - debian:bookworm

ARG BASE=debian:bookworm

# ---- build: the CI path (scripts/bootstrap.sh, scripts/build.sh) on a minimal Debian 12 ---------
FROM ${BASE} AS build
# TAUGUARD_NO_WEB: scripts/build.sh's own bootstrap run leaves web/'s part out too.
ENV DEBIAN_FRONTEND=noninteractive TAUGUARD_NO_WEB=1
# The same absolute source and build paths as the host's build (scripts/test-containers.sh passes
# them): the compile definitions hold the source path, so only then can the compiler cache the
# host filled answer here.
ARG TAUGUARD_SRC=/opt/tauguard/src
ARG TAUGUARD_BUILD=/opt/tauguard/src/build
# The set-up CI runs, so that building this stage proves it complete on a minimal Debian 12;
# without web/'s part (--no-web: Node.js, npm ci, Chromium), which the executables do not need.
COPY scripts/bootstrap.sh ${TAUGUARD_SRC}/scripts/bootstrap.sh
RUN ${TAUGUARD_SRC}/scripts/bootstrap.sh --no-web && rm -rf /var/lib/apt/lists/*
# The compiler cache hits only where every header is byte for byte the host's: with the host
# build's package versions (scripts/test-containers.sh passes those of the compiler and of every
# package with headers), the ones that differ here are installed at the host's version; where the
# archive no longer has it, the log says so and the objects including those headers miss.
ARG TAUGUARD_HOST_PACKAGES=
RUN want=""; for pv in ${TAUGUARD_HOST_PACKAGES}; do p="${pv%%=*}"; v="${pv#*=}"; \
      have="$(dpkg-query -W -f '${Version}' "$p" 2>/dev/null)" || continue; \
      [ "$have" = "$v" ] || want="$want $p=$v"; done; \
    if [ -z "${TAUGUARD_HOST_PACKAGES}" ]; then echo "build stage: no host package versions given"; \
    elif [ -z "$want" ]; then echo "build stage: compiler and headers at the host build's versions"; \
    else echo "build stage: installing the host build's versions:$want"; \
      { apt-get update -q && apt-get install -y -q --no-install-recommends --allow-downgrades $want; } \
        || echo "build stage: the archive lacks some of the host's versions: objects including their headers will miss the compiler cache"; \
      rm -rf /var/lib/apt/lists/*; fi
COPY . ${TAUGUARD_SRC}
# A compiler cache mounted at /ccache (podman build -v HOST_CCACHE:/ccache; scripts/build.sh says
# in the log whether one is used, and its hit rate). Without it, a cold compile (docs/containers.md).
ARG CCACHE_BASEDIR=
ARG TAUGUARD_TARGETS="tauguard_sim_bridge tauguard_collision_server tauguard_controller tauguard_monitor tauguard_robot_bridge tauguard_udp_sim_peer"
RUN if [ -d /ccache ] && [ -n "$(ls -A /ccache 2>/dev/null)" ]; then export CCACHE_DIR=/ccache; \
      echo "build stage: compiler cache mounted at /ccache"; \
    else export CCACHE_DISABLE=1; \
      echo "build stage: no compiler cache mounted at /ccache: a cold compile"; fi \
 && export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$TAUGUARD_SRC}" \
 && TAUGUARD_BUILD_DIR=${TAUGUARD_BUILD} ${TAUGUARD_SRC}/scripts/build.sh ${TAUGUARD_TARGETS} \
 && install -d /opt/tauguard/bin \
 && for t in ${TAUGUARD_TARGETS}; do install -m 0755 -s ${TAUGUARD_BUILD}/$t /opt/tauguard/bin/; done
# What the runtime stage installs: the Debian packages that own the shared libraries the
# executables load (ldd), computed here so the list cannot drift from the code.
RUN ${TAUGUARD_SRC}/docker/runtime-packages.sh /opt/tauguard/bin/* > /opt/tauguard/runtime-packages \
 && echo "runtime packages:" $(cat /opt/tauguard/runtime-packages)

# ---- runtime: the shared libraries only (no compiler, no -dev package, no Java), non-root -------
FROM ${BASE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /opt/tauguard/runtime-packages /opt/tauguard/runtime-packages
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends $(cat /opt/tauguard/runtime-packages) \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /var/cache/apt/* /var/log/apt /var/log/dpkg.log \
      /usr/share/doc/* /usr/share/man/* /usr/share/locale/* \
 && useradd --system --uid 10001 --user-group --no-create-home --home-dir /var/lib/tauguard \
      --shell /usr/sbin/nologin tauguard \
 && install -d -o tauguard -g tauguard /var/lib/tauguard
# Default configuration (no secrets) baked in; docker/compose.yml mounts the host's files over it.
# DDS Security credentials are never in an image: they are mounted read-only, each container
# only its own identity (docker/compose.yml, TAUGUARD_SECURITY_DIR).
COPY config /etc/tauguard
# Between containers DDS runs over UDP only: the tauguard_network participant profile has no
# shared-memory transport (config/dds_profiles.xml).
ENV TAUGUARD_CONFIG_DIR=/etc/tauguard \
    TAUGUARD_DDS_PROFILES=/etc/tauguard/dds_profiles.xml \
    TAUGUARD_PARTICIPANT_PROFILE=tauguard_network \
    TAUGUARD_DOMAIN_ID=0
USER tauguard
WORKDIR /var/lib/tauguard

# ---- one image per process ----------------------------------------------------------------------
FROM runtime AS sim_bridge
COPY --from=build /opt/tauguard/bin/tauguard_sim_bridge /opt/tauguard/bin/
ENTRYPOINT ["/opt/tauguard/bin/tauguard_sim_bridge"]
CMD ["--robot", "/etc/tauguard/robots/justin19.urdf", "--collision-model", "/etc/tauguard/robots/justin19.collision.yaml"]

FROM runtime AS collision_server
COPY --from=build /opt/tauguard/bin/tauguard_collision_server /opt/tauguard/bin/
ENTRYPOINT ["/opt/tauguard/bin/tauguard_collision_server"]
CMD ["--robot", "/etc/tauguard/robots/justin19.collision.yaml"]

FROM runtime AS controller
COPY --from=build /opt/tauguard/bin/tauguard_controller /opt/tauguard/bin/
ENTRYPOINT ["/opt/tauguard/bin/tauguard_controller"]
CMD ["--robot", "/etc/tauguard/robots/justin19.urdf", "--config", "/etc/tauguard/controller.yaml"]

FROM runtime AS monitor
COPY --from=build /opt/tauguard/bin/tauguard_monitor /opt/tauguard/bin/
ENTRYPOINT ["/opt/tauguard/bin/tauguard_monitor"]
CMD []

FROM runtime AS robot_bridge
COPY --from=build /opt/tauguard/bin/tauguard_robot_bridge /opt/tauguard/bin/tauguard_udp_sim_peer /opt/tauguard/bin/
# State packets from the robot arrive here (--udp-port); torques go back to their sender.
EXPOSE 47800/udp
ENTRYPOINT ["/opt/tauguard/bin/tauguard_robot_bridge"]
CMD ["--robot", "/etc/tauguard/robots/justin19.urdf", "--collision-model", "/etc/tauguard/robots/justin19.collision.yaml", "--udp-bind", "0.0.0.0", "--udp-port", "47800"]

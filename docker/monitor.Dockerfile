# syntax=docker/dockerfile:1
# tauguard monitor: the monitor (reads every topic; live table, --json, --csv).
#
# Build from the repository root (the context must hold scripts/, config/ and the sources):
#   docker build -f docker/monitor.Dockerfile -t tauguard/monitor .
# or all images at once: docker compose -f docker/compose.yml build (see docs/containers.md).
#
# The steps are those of CI (scripts/build.sh): scripts/bootstrap.sh installs the Debian 12
# packages, then the same CMake configure (Release) and build. The build stage is identical in
# the five Dockerfiles of docker/, so it is built once and shared from the cache.

# ---- build: exactly the CI path ---------------------------------------------------------------
FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/bootstrap.sh /opt/tauguard/src/scripts/bootstrap.sh
RUN /opt/tauguard/src/scripts/bootstrap.sh && rm -rf /var/lib/apt/lists/*
COPY . /opt/tauguard/src
RUN TAUGUARD_BUILD_DIR=/opt/tauguard/build /opt/tauguard/src/scripts/build.sh

# ---- runtime: the same packages, the process binary, the default configuration ---------------
FROM debian:bookworm
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/bootstrap.sh /opt/tauguard/scripts/bootstrap.sh
RUN /opt/tauguard/scripts/bootstrap.sh && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/tauguard/build/tauguard_monitor /opt/tauguard/bin/
# Default configuration baked in; docker/compose.yml mounts the host's files over it.
COPY config /etc/tauguard
RUN useradd --system --uid 10001 --user-group --no-create-home --home-dir /var/lib/tauguard \
      --shell /usr/sbin/nologin tauguard \
 && install -d -o tauguard -g tauguard /var/lib/tauguard
# Between containers DDS runs over UDP only: the tauguard_network participant profile has no
# shared-memory transport (config/dds_profiles.xml).
ENV TAUGUARD_CONFIG_DIR=/etc/tauguard \
    TAUGUARD_DDS_PROFILES=/etc/tauguard/dds_profiles.xml \
    TAUGUARD_PARTICIPANT_PROFILE=tauguard_network \
    TAUGUARD_DOMAIN_ID=0
USER tauguard
WORKDIR /var/lib/tauguard
ENTRYPOINT ["/opt/tauguard/bin/tauguard_monitor"]
CMD []

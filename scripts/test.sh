#!/usr/bin/env bash
# The test command: install what is missing, build, run every test (ctest), then the services in
# separate containers (scripts/test-containers.sh, docs/containers.md).
#   TAUGUARD_SKIP_CONTAINERS=1   leave the container test out (said in the log)
# The container test needs root (rootful podman: bridge networks); run as another user it is
# left out with a line saying so.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TAUGUARD_BUILD_DIR:-$root/build}"
# The fuzz test (tests/fuzz) builds with clang, the container test needs podman: install them
# with everything else, up front.
"$root/scripts/bootstrap.sh" --fuzz --containers
"$root/scripts/build.sh"
(cd "$build" && ctest --output-on-failure -j"$(nproc)" --timeout 900)
if [ "${TAUGUARD_SKIP_CONTAINERS:-0}" = 1 ]; then
  echo "test: the container test left out (TAUGUARD_SKIP_CONTAINERS=1)"
elif [ "$(id -u)" -ne 0 ]; then
  echo "test: the container test left out: scripts/test-containers.sh needs root (rootful podman)"
else
  TAUGUARD_BUILD_DIR="$build" "$root/scripts/test-containers.sh"
fi

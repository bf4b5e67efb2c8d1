#!/usr/bin/env bash
# The test command: install what is missing, build, run every test (ctest's summary), then the
# services in separate containers (scripts/test-containers.sh); fails if either failed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TAUGUARD_BUILD_DIR:-$root/build}"
# The fuzz test (tests/fuzz) builds with clang, the container test needs podman: install them
# with everything else, up front.
"$root/scripts/bootstrap.sh" --fuzz --containers
"$root/scripts/build.sh"
cd "$build"
ctest_rc=0
ctest --output-on-failure -j"$(nproc)" --timeout 900 || ctest_rc=$?
# After the other tests: its build stage reuses the compiler cache the build above filled.
containers_rc=0
"$root/scripts/test-containers.sh" || containers_rc=$?
echo "test: ctest $([ $ctest_rc -eq 0 ] && echo passed || echo "FAILED ($ctest_rc)"), containers $([ $containers_rc -eq 0 ] && echo passed || echo "FAILED ($containers_rc)")"
[ $ctest_rc -eq 0 ] && [ $containers_rc -eq 0 ]

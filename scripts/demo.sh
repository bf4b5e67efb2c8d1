#!/usr/bin/env bash
# The main job: install what is missing, build, run `tauguard demo` (arguments are passed on).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TAUGUARD_BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
exec "$build/tauguard" demo "$@"

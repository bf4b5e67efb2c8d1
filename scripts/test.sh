#!/usr/bin/env bash
# The test command: install what is missing, build, run every test; ends with ctest's summary.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TAUGUARD_BUILD_DIR:-$root/build}"
# The fuzz test (tests/fuzz) builds with clang: install it with everything else, up front.
"$root/scripts/bootstrap.sh" --fuzz
"$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure -j"$(nproc)" --timeout 900

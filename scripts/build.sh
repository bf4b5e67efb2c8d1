#!/usr/bin/env bash
# Bootstraps (apt), configures and builds tauguard into ./build (or $TAUGUARD_BUILD_DIR).
#   scripts/build.sh [TARGET...]   only these targets (default: everything)
# With ccache installed (scripts/bootstrap.sh installs it) the compiles go through it, and the
# log says so (its directory, and its hit rate at the end); without it, the log says that too.
# scripts/test-containers.sh mounts the same cache into the image build stage.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TAUGUARD_BUILD_DIR:-$root/build}"
"$root/scripts/bootstrap.sh"
launcher=()
if [ -n "${CCACHE_DISABLE:-}" ]; then
  echo "build: ccache disabled (CCACHE_DISABLE set): compiling without a cache"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER= -DCMAKE_C_COMPILER_LAUNCHER=)
elif command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  echo "build: compiling through ccache (cache $(ccache -k cache_dir), base $CCACHE_BASEDIR)"
  ccache -z >/dev/null
else
  echo "build: ccache not installed: compiling without a cache"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER= -DCMAKE_C_COMPILER_LAUNCHER=)
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}" "${launcher[@]}" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$build" -j"$(nproc)" "${targets[@]}"
if [ "${launcher[0]}" = "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache" ]; then
  ccache -s | grep -E -i '^ *(hits|misses|cache hit|cache miss)' | sed 's/^/build: ccache /' || true
fi

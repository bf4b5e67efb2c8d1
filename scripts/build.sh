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
  # ccache hashes the locale variables (they change the compiler's messages): one locale here,
  # so that the host's compiles and the image build stage's (no locale set) hash the same.
  export LANG=C.UTF-8
  unset LC_ALL LC_CTYPE LC_MESSAGES
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  echo "build: compiling through ccache (cache $(ccache -k cache_dir), base $CCACHE_BASEDIR)"
  ccache_counts() { ccache --print-stats | awk '$1 ~ /^(direct_cache_hit|preprocessed_cache_hit)$/ {h += $2} $1 == "cache_miss" {m = $2} END {print h + 0, m + 0}'; }
  read -r hits0 misses0 < <(ccache_counts)
else
  echo "build: ccache not installed: compiling without a cache"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER= -DCMAKE_C_COMPILER_LAUNCHER=)
fi
# TAUGUARD_NO_WEB=1 (the images' build stage): without tauguard_viz and the web/ tests, which
# need node and web/node_modules (scripts/bootstrap.sh leaves them out then too).
web=(-DTAUGUARD_WEB=ON)
if [ "${TAUGUARD_NO_WEB:-0}" = 1 ]; then
  echo "build: TAUGUARD_NO_WEB=1: without tauguard_viz and the web/ tests"
  web=(-DTAUGUARD_WEB=OFF)
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}" "${launcher[@]}" "${web[@]}" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$build" -j"$(nproc)" "${targets[@]}"
if [ "${launcher[0]}" = "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache" ]; then
  read -r hits1 misses1 < <(ccache_counts)
  echo "build: ccache: $((hits1 - hits0)) hits, $((misses1 - misses0)) misses in this build"
fi

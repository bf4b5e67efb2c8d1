#!/usr/bin/env bash
# Installs, as root with apt, every Debian 12 package tauguard needs to build, test and run.
# Packages already present are left alone; nothing is downloaded from anywhere but apt.
#   scripts/bootstrap.sh          what the build, the tests and the demo need
#   scripts/bootstrap.sh --fuzz   also clang and its sanitizer runtime (scripts/fuzz.sh)
#   scripts/bootstrap.sh --containers
#                                 also the container engine of scripts/test-containers.sh
#   scripts/bootstrap.sh --no-web also without what only web/ needs (Node.js and npm, npm ci of
#                                 web/package-lock.json, Chromium): the images' build stage, which
#                                 builds the executables only (docker/Dockerfile); also with
#                                 TAUGUARD_NO_WEB=1 in the environment (scripts/build.sh runs
#                                 this script without flags)
#   (flags may be combined; scripts/test.sh gives --fuzz)
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  libeigen3-dev
  liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev libtinyxml2-dev
  libfcl-dev
  libassimp-dev  # tauguard fit: STL, COLLADA, OBJ meshes
  libmujoco-dev libqhull-dev  # tauguard fit (convex hulls); mujoco's CMake config names /usr/include/libqhull_r
  libgl-dev libglx-dev  # mujoco's CMake config finds OpenGL (absent on a minimal Debian 12)
  libfastrtps-dev libfastcdr-dev fastddsgen
  libspdlog-dev libfmt-dev
  libyaml-cpp-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  gnuplot-nox
  openssl  # scripts/make_security.sh (DDS Security credentials; the security tests run it)
  iproute2 nftables  # the network-namespace tests (ip netns, veth, bridge; nft loss rules)
  ccache  # scripts/build.sh compiles through it; the image build stage reuses the host's cache
  libzstd-dev liblz4-dev  # MCAP recordings (apps/record)
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev  # tauguard_viz (apps/viz)
)
# web/ (the page's libraries and the JavaScript tests): the built-in page's test runs in
# headless Chromium (playwright-core).
WEB_PACKAGES=(chromium)
web=1
[ "${TAUGUARD_NO_WEB:-0}" = 1 ] && web=0

for arg in "$@"; do
  case "$arg" in
    --fuzz) PACKAGES+=(clang libclang-rt-14-dev) ;;
    # podman with runc (crun fails in some sandboxes: docs/containers.md), its networking
    # (netavark, aardvark-dns, iptables), catatonit for `init: true`, podman-compose, and
    # mmdebstrap to make the debian:bookworm base image from Debian's archive.
    --no-web) web=0 ;;
    --containers)
      PACKAGES+=(podman runc conmon netavark aardvark-dns iptables catatonit podman-compose
                 mmdebstrap) ;;
    *)
      echo "usage: scripts/bootstrap.sh [--fuzz] [--containers] [--no-web]" >&2
      exit 2 ;;
  esac
done

# node and npm (web/): Debian's nodejs and npm unless a node with its npm is already installed
# (another build of nodejs would conflict).
if [ "$web" -eq 1 ]; then
  PACKAGES+=("${WEB_PACKAGES[@]}")
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    PACKAGES+=(nodejs npm)
  fi
else
  echo "bootstrap: --no-web: without Node.js, npm, web/node_modules and Chromium (web/ and its tests need them)"
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# web/node_modules from the committed lock file (npm ci) when it is absent or older than the lock
# file: nothing is fetched at build, test or run time.
install_web() {
  [ "$web" -eq 1 ] || return 0
  local dir
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/web"
  if [ ! -f "$dir/node_modules/.package-lock.json" ] ||
     [ "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]; then
    echo "bootstrap: npm ci in web/ (web/package-lock.json)"
    (cd "$dir" && npm ci --no-audit --no-fund)
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "bootstrap: all ${#PACKAGES[@]} packages present"
  install_web
  exit 0
fi

echo "bootstrap: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "bootstrap: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
install_web

#!/usr/bin/env bash
# Installs, as root with apt, every Debian 12 package tauguard needs to build, test and run.
# Packages already present are left alone; nothing is downloaded from anywhere but apt.
#   scripts/bootstrap.sh          what the build, the tests and the demo need
#   scripts/bootstrap.sh --fuzz   also clang and its sanitizer runtime (scripts/fuzz.sh)
#   scripts/bootstrap.sh --containers
#                                 also the container engine of scripts/test-containers.sh
#   (both flags may be given; scripts/test.sh gives --fuzz)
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
  chromium  # the built-in page's test in headless Chromium (playwright-core)
)

for arg in "$@"; do
  case "$arg" in
    --fuzz) PACKAGES+=(clang libclang-rt-14-dev) ;;
    # podman with runc (crun fails in some sandboxes: docs/containers.md), its networking
    # (netavark, aardvark-dns, iptables), catatonit for `init: true`, podman-compose, and
    # mmdebstrap to make the debian:bookworm base image from Debian's archive.
    --containers)
      PACKAGES+=(podman runc conmon netavark aardvark-dns iptables catatonit podman-compose
                 mmdebstrap) ;;
    *)
      echo "usage: scripts/bootstrap.sh [--fuzz] [--containers]" >&2
      exit 2 ;;
  esac
done

# node and npm (web/: the page's libraries and the JavaScript tests): Debian's nodejs and npm
# unless a node with its npm is already installed (another build of nodejs would conflict).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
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
  local web
  web="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/web"
  if [ ! -f "$web/node_modules/.package-lock.json" ] ||
     [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
    echo "bootstrap: npm ci in web/ (web/package-lock.json)"
    (cd "$web" && npm ci --no-audit --no-fund)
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

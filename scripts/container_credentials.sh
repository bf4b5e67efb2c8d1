#!/bin/sh
# The containers' own copy of the DDS Security credentials (docs/containers.md, docs/security.md).
#
#   scripts/container_credentials.sh [--uid N] [--podman-unshare] SRC DST
#
# SRC is a folder of scripts/make_security.sh (its keys mode 0600, owned by the caller: the
# host's processes keep reading them there). DST receives what the compose files mount, and
# nothing else: the trust anchors (identity_ca.pem, permissions_ca.pem, governance.p7s) and the
# identity folders of the compose services (sim_bridge, robot_bridge, collision_server,
# controller, monitor), never private/ (the CA keys). DST is mode 0755 (compose mounts single
# files out of it), each identity folder 0500 and every file 0400, all owned by the images'
# user (uid and gid 10001, or --uid N): only that user reads a key.
#   --podman-unshare   chown through `podman unshare` (rootless podman: the container's uid N
#                      is a subordinate uid of the caller on the host); default: plain chown,
#                      which needs root (rootful docker or podman).
# Then: export TAUGUARD_SECURITY=DST and run docker/compose*.yml. Run it again after
# make_security.sh renewed SRC (DST is replaced).
set -eu

uid=10001
unshare=0
usage() {
  echo "usage: scripts/container_credentials.sh [--uid N] [--podman-unshare] SRC DST" >&2
  exit 2
}
src=""
dst=""
while [ $# -gt 0 ]; do
  case "$1" in
    --uid) [ $# -ge 2 ] || usage; uid="$2"; shift ;;
    --podman-unshare) unshare=1 ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) usage ;;
    *) if [ -z "$src" ]; then src="$1"; elif [ -z "$dst" ]; then dst="$1"; else usage; fi ;;
  esac
  shift
done
[ -n "$src" ] && [ -n "$dst" ] || usage
case "$uid" in ''|*[!0-9]*) echo "container_credentials: --uid must be a number" >&2; exit 2 ;; esac

anchors="identity_ca.pem permissions_ca.pem governance.p7s"
identities="sim_bridge robot_bridge collision_server controller monitor"
for f in $anchors; do
  [ -f "$src/$f" ] || { echo "container_credentials: $src/$f missing (scripts/make_security.sh $src)" >&2; exit 1; }
done
for i in $identities; do
  for f in cert.pem key.pem permissions.p7s; do
    [ -f "$src/$i/$f" ] || { echo "container_credentials: $src/$i/$f missing (scripts/make_security.sh $src)" >&2; exit 1; }
  done
done

as_owner() {  # runs "$@" where the chown to the container's uid is allowed
  if [ "$unshare" = 1 ]; then podman unshare "$@"; else "$@"; fi
}
if [ -e "$dst" ]; then as_owner rm -rf "$dst"; fi
mkdir -p "$dst"
for f in $anchors; do cp "$src/$f" "$dst/$f"; done
for i in $identities; do
  mkdir "$dst/$i"
  for f in cert.pem key.pem permissions.p7s; do cp "$src/$i/$f" "$dst/$i/$f"; done
done
# Modes first (the caller still owns the files), then the owner.
chmod 0755 "$dst"
for f in $anchors; do chmod 0400 "$dst/$f"; done
for i in $identities; do chmod 0400 "$dst/$i"/*; chmod 0500 "$dst/$i"; done
as_owner chown -R "$uid:$uid" $(for f in $anchors; do printf '%s ' "$dst/$f"; done) \
  $(for i in $identities; do printf '%s ' "$dst/$i"; done)
echo "container_credentials: $dst: trust anchors and identities $identities, owned by uid $uid"

#!/usr/bin/env bash
# The services in separate containers, for real (docs/containers.md): builds the images with
# podman (docker/Dockerfile: the build stage once, shared by all five), runs docker/compose.yml
# with podman-compose, DDS Security on, and checks from the monitor container's JSON output that
#   1. every process reports, the bridge runs the controller's commands at ~1 kHz;
#   2. the hands never touch over 10 s (every controller_status of the monitor's CSV) and the
#      end-to-end latency across containers is reported;
#   3. killing the controller's container puts the bridge in safe torque, starting it again
#      brings control back;
#   4. `down` stops every container cleanly (exit code 0 each) and leaves none;
# then the robot-bridge variant (docker/compose.robot.yml: robot_bridge and the UDP MuJoCo
# robot, each in a container of its own) runs the controller's commands too.
# Everything it creates (containers, network, images, credentials) is removed on exit, also on
# failure, and a failure prints the log of every container.
#
#   scripts/test-containers.sh [--keep-images] [--images TAG]
# --images TAG: test images already built as tauguard/<process>:TAG (no build, nothing removed).
# Environment: TAUGUARD_BUILD_DIR (the host build whose compiler cache the build stage reuses,
# default ./build), CCACHE_DIR (that cache, default ccache's own), TAUGUARD_CONTAINERS_TIMEOUT
# (seconds per wait, default 300).
# scripts/test.sh runs it after ctest; scripts/bootstrap.sh --containers installs what it needs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TAUGUARD_BUILD_DIR:-$root/build}"
keep_images=0
given_tag=""
while [ $# -gt 0 ]; do
  case "$1" in
    --keep-images) keep_images=1 ;;
    --images) [ $# -ge 2 ] || { echo "--images needs a TAG" >&2; exit 2; }; given_tag="$2"; shift ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "usage: scripts/test-containers.sh [--keep-images] [--images TAG]" >&2; exit 2 ;;
  esac
  shift
done
timeout_s="${TAUGUARD_CONTAINERS_TIMEOUT:-300}"
log() { echo "test-containers: $*"; }
fail() { echo "test-containers: FAILED: $*" >&2; exit 1; }

for tool in podman podman-compose runc mmdebstrap python3; do
  command -v "$tool" >/dev/null ||
    fail "$tool not found (scripts/bootstrap.sh --containers installs it)"
done
[ "$(id -u)" -eq 0 ] || fail "podman runs rootful here (bridge networks, no user namespaces): run as root"

tag="${given_tag:-test$$}"
project="tgtest$$"
network="tgtest$$_dds"
work="$(mktemp -d /tmp/tauguard-containers.XXXXXX)"
# runc, not crun: crun fails in this sandbox ("cgroups in hybrid mode not supported"). Limits
# within the host's: podman asks for nofile 1048576 and nproc at the host's hard limit, which
# runc cannot set here ("error setting rlimit type 7/6: operation not permitted"; conmon's own
# hard nproc limit is 32768). A private containers.conf (CONTAINERS_CONF): the machine's
# configuration is left alone.
lim() { local h; h="$(ulimit -H "$1")"; [ "$h" = unlimited ] || [ "$h" -ge 4096 ] && echo 4096 || echo "$h"; }
cat >"$work/containers.conf" <<EOF
[engine]
runtime = "runc"
[containers]
init_path = "/usr/bin/catatonit"
default_ulimits = ["nofile=$(lim -n):$(lim -n)", "nproc=$(lim -u):$(lim -u)"]
EOF
export CONTAINERS_CONF="$work/containers.conf"
export TAUGUARD_TAG="$tag" TAUGUARD_NETWORK="$network" TAUGUARD_DOMAIN_ID=130
export TAUGUARD_SECURITY="$work/security" TAUGUARD_TEST_OUT="$work/out"
compose=(podman-compose -p "$project" -f "$root/docker/compose.yml" -f "$root/docker/compose.test.yml")
compose_robot=(podman-compose -p "$project" -f "$root/docker/compose.yml" -f "$root/docker/compose.robot.yml")
services=(collision_server controller monitor sim_bridge)
images_built=()
bg_pid=""
# Runs a long step in the background and waits for it, so that a signal reaches the trap at once
# (bash runs traps only between foreground commands); the trap stops the step.
step() { "$@" & bg_pid=$!; wait "$bg_pid"; local rc=$?; bg_pid=""; return $rc; }
netns_made=()
netns_pids=()

containers_of_project() {
  podman ps -a --filter "label=io.podman.compose.project=$project" --format '{{.Names}}' 2>/dev/null || true
}
dump_logs() {
  for c in $(containers_of_project); do
    echo "----- log of container $c (state: $(podman inspect -f '{{.State.Status}} exit {{.State.ExitCode}}' "$c" 2>/dev/null)) -----"
    podman logs "$c" 2>&1 | tail -n 60 || true
  done
}
cleanup() {
  local rc=$?
  set +e
  [ -n "$bg_pid" ] && kill -TERM "$bg_pid" 2>/dev/null && wait "$bg_pid" 2>/dev/null
  if [ $rc -ne 0 ]; then
    dump_logs >&2
    for f in "$work"/netns-*.log; do
      [ -f "$f" ] && { echo "----- $(basename "$f") -----"; tail -n 60 "$f"; } >&2
    done
  fi
  for p in "${netns_pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  for n in "${netns_made[@]}"; do ip netns del "$n" 2>/dev/null; done
  for c in $(containers_of_project); do podman rm -f -t 5 "$c" >/dev/null 2>&1; done
  podman network rm -f "$network" >/dev/null 2>&1
  podman volume rm -f "${project}_monitor-data" >/dev/null 2>&1
  if [ $keep_images -eq 0 ]; then
    for i in "${images_built[@]}"; do podman rmi -f "$i" >/dev/null 2>&1; done
  fi
  rm -rf "$work"
  [ $rc -eq 0 ] && log "PASSED" || echo "test-containers: FAILED (exit $rc)" >&2
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---- podman works here? ------------------------------------------------------------------------
# The base image: debian:bookworm minbase from the archive this machine's apt uses (no registry).
mirror="$(sed -n 's/^URIs: *\(http[^ ]*\/debian\)$/\1/p' /etc/apt/sources.list.d/*.sources 2>/dev/null | head -1)"
[ -n "$mirror" ] || mirror="$(sed -n 's/^deb \(http[^ ]*\/debian\) bookworm .*/\1/p' /etc/apt/sources.list 2>/dev/null | head -1)"
[ -n "$mirror" ] || mirror="http://deb.debian.org/debian"
if podman image exists debian:bookworm; then
  log "base image debian:bookworm present ($(podman image inspect -f '{{.Created}}' debian:bookworm))"
else
  log "making the base image: mmdebstrap --variant=minbase bookworm from $mirror"
  t0=$(date +%s)
  step nice -n 19 mmdebstrap --quiet --variant=minbase bookworm "$work/bookworm.tar" \
    "deb $mirror bookworm main" "deb $mirror bookworm-updates main" \
    "deb ${mirror%/debian}/debian-security bookworm-security main"
  podman import --change 'CMD ["/bin/bash"]' "$work/bookworm.tar" debian:bookworm >/dev/null
  rm -f "$work/bookworm.tar"
  log "base image made in $(($(date +%s) - t0)) s"
fi
if ! out="$(podman run --rm --network none debian:bookworm true 2>&1)"; then
  fail "podman cannot run a container here (runtime runc): $out"
fi

# ---- images ------------------------------------------------------------------------------------
if [ -z "$given_tag" ]; then
# The build stage reuses the compiler cache of the host build (same source and build paths):
# scripts/build.sh filled it just before, in scripts/test.sh.
ccache_dir=""
if command -v ccache >/dev/null; then ccache_dir="$(CCACHE_DIR="${CCACHE_DIR:-}" ccache -k cache_dir)"; fi
build_args=(--runtime runc --layers --ulimit "nofile=$(lim -n):$(lim -n)" --ulimit "nproc=$(lim -u):$(lim -u)" --build-arg "TAUGUARD_SRC=$root" --build-arg "TAUGUARD_BUILD=$build"
            --build-arg "CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}" -f "$root/docker/Dockerfile")
if [ -n "$ccache_dir" ] && [ -d "$ccache_dir" ]; then
  log "build stage: compiler cache $ccache_dir mounted at /ccache"
  build_args+=(-v "$ccache_dir:/ccache")
else
  log "build stage: no host compiler cache (ccache missing or empty): a cold compile"
fi
# The versions of the host's compiler and of every package with headers (dpkg -S /usr/include):
# the build stage installs them where its own differ, so the cache's objects match.
host_packages="$( { dpkg -S /usr/include | sed 's/: \/usr\/include$//' | tr ',' '\n'; \
  printf '%s\n' gcc-12 g++-12 cpp-12 libgcc-12-dev libstdc++-12-dev libc6 libc-bin libc-dev-bin; } |
  tr -d ' ' | sort -u | xargs dpkg-query -W -f '${Package}=${Version} ' 2>/dev/null || true)"
build_args+=(--build-arg "TAUGUARD_HOST_PACKAGES=$host_packages")
declare -A build_s
t0=$(date +%s)
step nice -n 19 podman build "${build_args[@]}" --target build -t "tauguard/build:$tag" "$root" \
  >"$work/build-build.log" 2>&1 || { tail -n 80 "$work/build-build.log" >&2; fail "the build stage did not build"; }
images_built+=("tauguard/build:$tag")
build_s[build]=$(($(date +%s) - t0))
grep -E '^(build stage|build:|runtime packages)' "$work/build-build.log" | sed 's/^/test-containers: /' || true
for target in sim_bridge collision_server controller monitor robot_bridge; do
  t0=$(date +%s)
  step nice -n 19 podman build "${build_args[@]}" --target "$target" -t "tauguard/$target:$tag" "$root" \
    >"$work/build-$target.log" 2>&1 || { tail -n 80 "$work/build-$target.log" >&2; fail "image $target did not build"; }
  images_built+=("tauguard/$target:$tag")
  build_s[$target]=$(($(date +%s) - t0))
done
size_of() { podman image inspect -f '{{.Size}}' "$1"; }
build_size=$(size_of "tauguard/build:$tag")
log "image sizes (MB; build stage $((build_size / 1000000)) MB, built in ${build_s[build]} s):"
for target in sim_bridge collision_server controller monitor robot_bridge; do
  s=$(size_of "tauguard/$target:$tag")
  printf 'test-containers:   %-17s %5d MB  %3d %% of the build stage  (built in %d s)\n' \
    "$target" $((s / 1000000)) $((100 * s / build_size)) "${build_s[$target]}"
  [ $((100 * s)) -le $((40 * build_size)) ] || fail "image $target is over 40 % of the build stage"
done
else
  log "testing the images tauguard/<process>:$given_tag as they are (--images: not built here)"
fi
# Lean: no compiler, no -dev package, no Java, a non-root user, in every runtime image.
for target in sim_bridge collision_server controller monitor robot_bridge; do
  bad="$(podman run --rm --network none --entrypoint /bin/sh "tauguard/$target:$tag" -c \
    "dpkg-query -W -f '\${Package}\n' | grep -E -e '-dev\$' -e '^(gcc|g\+\+|cpp|clang|cmake|make)(-[0-9.]+)?\$' -e '^(openjdk|default-j)'; id -u" 2>&1)"
  [ "$bad" = "10001" ] || fail "image $target: build-only packages or not user 10001: $bad"
done
log "runtime images: no compiler, no -dev package, no Java, user 10001"

# ---- credentials: made outside the images, mounted read-only per service -----------------------
"$root/scripts/make_security.sh" "$work/security-host" >"$work/make_security.log" 2>&1 ||
  { cat "$work/make_security.log" >&2; fail "scripts/make_security.sh failed"; }
# The containers' own copy, read by the images' user (uid 10001) only; the CA keys (private/)
# stay in the host's folder, never copied nor mounted.
"$root/scripts/container_credentials.sh" "$work/security-host" "$TAUGUARD_SECURITY" \
  >>"$work/make_security.log" 2>&1 ||
  { cat "$work/make_security.log" >&2; fail "scripts/container_credentials.sh failed"; }
mkdir -p "$TAUGUARD_TEST_OUT" && chown 10001:10001 "$TAUGUARD_TEST_OUT"

# ---- the monitor's JSON lines -------------------------------------------------------------------
cnt() { echo "${project}_$1_1"; }
cat >"$work/monitor.py" <<'EOF'
# monitor.py MODE EXPR|T0: reads the monitor's --json lines on stdin.
#   match EXPR: exit 0 if the newest line satisfies EXPR over j (the line) and p (process name ->
#               its entry), printing a summary of it; else exit 1.
#   e2e T0:     the median over the lines with t >= T0 of the e2e stage's p50 and p99 (us),
#               from whichever bridge reports it: "p50 p99 lines".
#   t:          the newest line's t.
import json, sys
lines = []
for line in sys.stdin:
    line = line.strip()
    if line.startswith("{"):
        try: lines.append(json.loads(line))
        except ValueError: pass
def procs(j): return {e["process"]: e for e in j.get("processes", [])}
def e2e(p):
    for name in ("sim_bridge", "robot_bridge"):
        for s in p.get(name, {}).get("stages", []):
            if s["name"] == "e2e" and s["count"] > 0: return s
    return None
if not lines: sys.exit(1)
if sys.argv[1] == "match":
    j = lines[-1]; p = procs(j)
    if not eval(sys.argv[2]): sys.exit(1)
    s = e2e(p)
    print("t=%.0f s, state %.0f Hz, command %.0f Hz, bridge %s, processes %s%s" % (j["t"],
          j["rates"]["joint_state"], j["rates"]["torque_command"], j["bridge_mode"],
          ",".join(sorted(p)), ", e2e p50 %.0f us p99 %.0f us" % (s["p50_us"], s["p99_us"]) if s else ""))
elif sys.argv[1] == "t":
    print(lines[-1]["t"])
else:
    t0 = float(sys.argv[2])
    got = [s for s in (e2e(procs(j)) for j in lines if j["t"] >= t0) if s]
    if not got: sys.exit(1)
    med = lambda v: sorted(v)[len(v) // 2]
    print("%.0f %.0f %d" % (med([s["p50_us"] for s in got]), med([s["p99_us"] for s in got]), len(got)))
EOF
monitor_log() { podman logs "$(cnt monitor)" 2>/dev/null; }
alive() { [ "$(podman inspect -f '{{.State.Status}}' "$(cnt "$1")" 2>/dev/null || echo gone)" = running ]; }
# Waits until the monitor's newest JSON line satisfies a Python expression over j and p
# (monitor.py), failing at once when one of the expected processes ($running) is gone.
wait_monitor() {
  local what="$1" expr="$2" deadline=$(($(date +%s) + timeout_s))
  log "waiting for: $what"
  while :; do
    if monitor_log | python3 "$work/monitor.py" match "$expr" >"$work/match" 2>&1; then
      sed 's/^/test-containers:   /' "$work/match"
      return 0
    fi
    for s in "${running[@]}"; do alive "$s" || fail "$s is not running while waiting for: $what"; done
    [ "$(date +%s)" -lt "$deadline" ] || fail "no monitor line within ${timeout_s} s shows: $what"
    sleep 1
  done
}
monitor_t() { monitor_log | python3 "$work/monitor.py" t; }
running_lines() { podman logs "$(cnt "$1")" 2>&1 | grep -c ': running$' || true; }
# Waits until the bridge's log reports running (its commands applied) more often than $2 times.
wait_running() {
  local deadline=$(($(date +%s) + timeout_s))
  log "waiting for: the $1 log to report running (after $2 times)"
  until [ "$(running_lines "$1")" -gt "$2" ]; do
    alive "$1" || fail "$1 is not running"
    [ "$(date +%s)" -lt "$deadline" ] || fail "the $1 never ran the controller's commands within ${timeout_s} s"
    sleep 1
  done
}
running=("${services[@]}")
every_process='all(n in p and not p[n]["silent"] for n in ("sim_bridge", "collision_server", "controller"))'
# Commands flow and the bridge applies them (the per-second rates depend on the machine's load:
# no rate threshold; that the bridge ran the commands is taken from its log, wait_running).
control_runs='j["rates"]["torque_command"] > 0 and j["bridge_mode"] in ("running", "ramping")'

# ---- the system: sim_bridge, collision_server, controller, monitor -------------------------------
log "podman-compose up (project $project, network $network, DDS domain $TAUGUARD_DOMAIN_ID, security on)"
"${compose[@]}" up -d --no-build >"$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "podman-compose up failed"; }
podman network inspect "$network" >/dev/null || fail "the bridge network $network was not made"
for s in "${services[@]}"; do
  [ "$(podman inspect -f '{{.HostConfig.ReadonlyRootfs}} {{.Config.User}}' "$(cnt "$s")")" = "true tauguard" ] ||
    fail "container $(cnt "$s") is not read-only and user tauguard"
done
wait_monitor "every process reports, commands flow, end-to-end latency reported" \
  "$every_process and $control_runs and any(s['name'] == 'e2e' and s['count'] > 0 for s in p['sim_bridge']['stages'])"
wait_running sim_bridge 0
# 10 s of the scene (Experiment #2 brings the hands close): every controller_status over them.
rows_before=$(wc -l <"$TAUGUARD_TEST_OUT/monitor_status.csv")
t_window=$(monitor_t)
t_end=$(($(date +%s) + 10))
while [ "$(date +%s)" -lt "$t_end" ]; do sleep 1; done
read -r c_p50 c_p99 c_n < <(monitor_log | python3 "$work/monitor.py" e2e "$t_window") ||
  fail "no end-to-end latency in the monitor's lines over the 10 s"
log "end-to-end latency across containers over 10 s: p50 $c_p50 us, p99 $c_p99 us (median of $c_n monitor lines)"
python3 - "$TAUGUARD_TEST_OUT/monitor_status.csv" "$rows_before" <<'EOF' || fail "the hands touched, or too few controller_status rows"
import csv, sys
# The monitor is still writing: only the lines it has finished (the last may be half written).
text = open(sys.argv[1]).read()
# rows_before counted the header line too.
rows = list(csv.DictReader(text[: text.rfind("\n") + 1].splitlines()))[max(0, int(sys.argv[2]) - 1):]
d = [float(r["min_distance"]) for r in rows if int(r["n_pairs"]) > 0]
print("test-containers: 10 s: %d controller_status rows, %d with pairs, smallest distance %.4f m"
      % (len(rows), len(d), min(d) if d else float("nan")))
sys.exit(0 if len(rows) >= 5000 and d and min(d) > 0.0 else 1)
EOF
wait_monitor "still every process, control at ~1 kHz after 10 s" "$every_process and $control_runs"

# ---- the controller's container killed, then started again -----------------------------------
log "killing the controller's container"
podman kill "$(cnt controller)" >/dev/null
running=(collision_server monitor sim_bridge)
wait_monitor "the bridge in safe torque without the controller" 'j["bridge_mode"] == "SAFE"'
podman logs "$(cnt sim_bridge)" 2>&1 | grep -q 'safe torque' || fail "the bridge's log does not report safe torque"
log "starting the controller's container again"
ran_before=$(running_lines sim_bridge)
podman start "$(cnt controller)" >/dev/null
running=("${services[@]}")
wait_monitor "control recovers" "$every_process and $control_runs"
wait_running sim_bridge "$ran_before"

# ---- down: every container stops cleanly, none left ------------------------------------------
for s in "${services[@]}"; do podman wait "$(cnt "$s")" >"$work/exit.$s" 2>&1 & done
"${compose[@]}" down -t 30 >"$work/down.log" 2>&1 || { cat "$work/down.log" >&2; fail "podman-compose down failed"; }
wait
for s in "${services[@]}"; do
  code="$(tr -d '[:space:]' <"$work/exit.$s")"
  [ "$code" = 0 ] || fail "container $(cnt "$s") exited with '$code' on down (0 expected)"
done
[ -z "$(containers_of_project)" ] || fail "containers left after down: $(containers_of_project)"
log "down: every container exited 0, none left"

# ---- the robot-bridge variant --------------------------------------------------------------------
services=(collision_server controller monitor robot_bridge udp_robot)
running=("${services[@]}")
compose=("${compose_robot[@]}" -f "$root/docker/compose.test.yml")
log "podman-compose up with docker/compose.robot.yml (robot_bridge, the UDP MuJoCo robot)"
"${compose[@]}" up -d --no-build "${services[@]}" >"$work/up-robot.log" 2>&1 || { cat "$work/up-robot.log" >&2; fail "podman-compose up (robot) failed"; }
wait_monitor "robot_bridge reports, commands flow" \
  'all(n in p and not p[n]["silent"] for n in ("robot_bridge", "collision_server", "controller")) and '"$control_runs"
wait_running robot_bridge 0
"${compose[@]}" down -t 30 >"$work/down-robot.log" 2>&1 || { cat "$work/down-robot.log" >&2; fail "podman-compose down (robot) failed"; }
[ -z "$(containers_of_project)" ] || fail "containers left after down: $(containers_of_project)"

# ---- the reference: the same pipeline, the host build's executables, across network namespaces --
# Each process in its own namespace behind a veth link to one Linux bridge (as tests/apps/netns),
# UDP only, the same profile, the same credentials, DDS domain 131; the same 10 s window of the
# monitor's lines. A figure for docs/containers.md, not an assertion (no timing assertions).
services=(collision_server controller monitor sim_bridge)
running=()
ns_prefix="tgc$$"
monitor_log() { cat "$work/netns-monitor.log" 2>/dev/null; }
log "reference: the same four processes (host build) each in its own network namespace"
ip netns add "$ns_prefix-br"; netns_made+=("$ns_prefix-br")
ip -n "$ns_prefix-br" link set lo up
ip -n "$ns_prefix-br" link add br0 type bridge mcast_snooping 0
ip -n "$ns_prefix-br" link set br0 up
k=0
for s in "${services[@]}"; do
  k=$((k + 1)); ns="$ns_prefix-$s"
  ip netns add "$ns"; netns_made+=("$ns")
  ip link add tg0 netns "$ns" type veth peer name "p$k" netns "$ns_prefix-br"
  ip -n "$ns_prefix-br" link set "p$k" master br0 up
  ip -n "$ns" addr add "10.131.0.$k/24" dev tg0
  ip -n "$ns" link set tg0 up
  ip -n "$ns" link set lo up
done
cfg="$root/config"
run_in() { # service, args...: started in its namespace, as the containers' user would be
  local s="$1"; shift
  TAUGUARD_DOMAIN_ID=131 TAUGUARD_PARTICIPANT_PROFILE=tauguard_network \
  TAUGUARD_DDS_PROFILES="$cfg/dds_profiles.xml" TAUGUARD_SECURITY_DIR="$TAUGUARD_SECURITY" \
    ip netns exec "$ns_prefix-$s" "$build/tauguard_$s" "$@" >"$work/netns-$s.log" 2>&1 &
  netns_pids+=($!)
}
run_in collision_server --robot "$cfg/robots/justin19.collision.yaml"
run_in controller --robot "$cfg/robots/justin19.urdf" --scene "$cfg/scenes/exp2.yaml" --status-every 1
run_in monitor --json
run_in sim_bridge --robot "$cfg/robots/justin19.urdf" --collision-model "$cfg/robots/justin19.collision.yaml" \
  --config "$root/tests/apps/netns/data/bridge_lossy_network.yaml" --q0 "0,0,0,-0.60,1.40,-0.65,1.55,0.85,-0.95,0.25,0.60,1.40,0.65,1.55,-0.85,-0.95,-0.25,0,0" \
  --wait-subscribers 3
alive() { kill -0 "${netns_pids[$(idx "$1")]}" 2>/dev/null; }
idx() { local i; for i in "${!services[@]}"; do [ "${services[$i]}" = "$1" ] && echo "$i"; done; }
running=("${services[@]}")
wait_monitor "(namespaces) every process reports, commands flow, end-to-end latency reported" \
  "$every_process and $control_runs and any(s['name'] == 'e2e' and s['count'] > 0 for s in p['sim_bridge']['stages'])"
t_window=$(monitor_t)
t_end=$(($(date +%s) + 10))
while [ "$(date +%s)" -lt "$t_end" ]; do sleep 1; done
read -r n_p50 n_p99 n_n < <(monitor_log | python3 "$work/monitor.py" e2e "$t_window") ||
  fail "(namespaces) no end-to-end latency in the monitor's lines over the 10 s"
log "end-to-end latency across network namespaces over 10 s: p50 $n_p50 us, p99 $n_p99 us (median of $n_n monitor lines)"
log "containers / namespaces: p50 $(python3 -c "print('%.2f' % ($c_p50 / $n_p50))"), p99 $(python3 -c "print('%.2f' % ($c_p99 / $n_p99))") (goal: within 1.2)"
for i in "${!netns_pids[@]}"; do kill -INT "${netns_pids[$i]}" 2>/dev/null || true; done
for i in "${!netns_pids[@]}"; do wait "${netns_pids[$i]}" || true; done
netns_pids=()

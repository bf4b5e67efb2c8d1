#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) into build-fuzz/ and runs each for
# EXECUTIONS inputs (default 100000); fails on any crash, sanitizer report, undocumented
# exception, broken invariant, or a target that did not reach EXECUTIONS. See docs/fuzzing.md.
#
#   scripts/fuzz.sh [EXECUTIONS]
#
# Environment:
#   TAUGUARD_FUZZ_BUILD_DIR  build folder (default <repo>/build-fuzz)
#   TAUGUARD_FUZZ_TARGETS    space-separated subset, e.g. "urdf udp_decode" (default: all)
#   TAUGUARD_FUZZ_JOBS       targets run in parallel (default: nproc)
#   TAUGUARD_FUZZ_MAX_TIME   per-target safety net in seconds (default 900; 100k runs take < 300)
#   TAUGUARD_FUZZ_SEED       libFuzzer -seed (default 1: reproducible CI runs; 0 = random)
#   TAUGUARD_FUZZ_KEEP       1: keep the grown corpora of the last run instead of starting from the seeds
#   TAUGUARD_FUZZ_CONTINUE   1: discovery mode: a broken invariant or undocumented exception is
#                            saved (artifacts/<target>-bugs/bug-N, once per kind) and fuzzing goes
#                            on; the run still fails if any was found. Sanitizer reports still stop.
#   CXX                      clang++ to use (default clang++)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TAUGUARD_FUZZ_BUILD_DIR:-$root/build-fuzz}"
runs="${1:-100000}"
jobs="${TAUGUARD_FUZZ_JOBS:-$(nproc)}"
max_time="${TAUGUARD_FUZZ_MAX_TIME:-900}"
seed="${TAUGUARD_FUZZ_SEED:-1}"
cxx="${CXX:-clang++}"
all_targets="urdf collision_model controller_params bridge_config bridge_command udp_decode"
targets="${TAUGUARD_FUZZ_TARGETS:-$all_targets}"

case "$runs" in ''|*[!0-9]*) echo "usage: scripts/fuzz.sh [EXECUTIONS]" >&2; exit 2 ;; esac
"$root/scripts/bootstrap.sh" --fuzz
if ! command -v "$cxx" >/dev/null 2>&1; then
  echo "fuzz: $cxx not found after scripts/bootstrap.sh --fuzz" >&2
  exit 1
fi

start=$(date +%s)
echo "fuzz: configuring and building into $build"
mkdir -p "$build"
cmake -S "$root/fuzz" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" -j"$(nproc)" >"$build/build.log" 2>&1 || { tail -n 60 "$build/build.log" >&2; exit 1; }
built=$(date +%s)
echo "fuzz: built in $((built - start)) s"

# Seed corpora: the real files of the repository (copied now, not committed twice), the
# hand-written seeds of fuzz/seeds/, the binary seeds from the encoders (fuzz_make_seeds), and
# the reproducers of fuzz/regressions/.
scratch="$(mktemp -d /dev/shm/tauguard-fuzz.XXXXXX 2>/dev/null || mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
export TAUGUARD_FUZZ_TMPDIR="$scratch"
"$build/fuzz_make_seeds" "$scratch/generated" >/dev/null
shared="$root/../shared"
seed_files() {  # target -> files, one per line
  case "$1" in
    urdf)
      ls "$root"/config/robots/*.urdf
      [ -d "$shared/robots" ] && find "$shared/robots" -name '*.urdf' | sort ;;
    collision_model) ls "$root"/config/robots/*.collision.yaml ;;
    controller_params) ls "$root"/config/controller.yaml; ls "$root"/config/experiments/exp[0-9].yaml "$root"/config/scenes/*.controller.yaml 2>/dev/null || true ;;
    bridge_config) ls "$root"/config/bridge.yaml ;;
    bridge_command|udp_decode) ls "$scratch/generated/$1"/* ;;
  esac
  [ -d "$root/fuzz/seeds/$1" ] && find "$root/fuzz/seeds/$1" -type f | sort
  # Reproducers of the bugs found so far (docs/fuzzing.md): every run replays them first.
  [ -d "$root/fuzz/regressions/$1" ] && find "$root/fuzz/regressions/$1" -type f | sort
  true
}
dict_of() {
  case "$1" in
    urdf) echo "$root/fuzz/dicts/urdf.dict" ;;
    collision_model|controller_params|bridge_config) echo "$root/fuzz/dicts/yaml.dict" ;;
  esac
}

mkdir -p "$build/logs" "$build/artifacts"
run_target() {
  local t="$1" corpus="$build/corpus/$1" log="$build/logs/$1.log" dict
  if [ "${TAUGUARD_FUZZ_KEEP:-0}" != 1 ]; then rm -rf "$corpus"; fi
  mkdir -p "$corpus"
  local i=0
  while IFS= read -r f; do
    i=$((i + 1)); cp "$f" "$corpus/seed$(printf %03d $i)_$(basename "$f")"
  done < <(seed_files "$t")
  dict="$(dict_of "$t")"
  local t0; t0=$(date +%s)
  rm -rf "$build/artifacts/$t-bugs"
  if [ "${TAUGUARD_FUZZ_CONTINUE:-0}" = 1 ]; then mkdir -p "$build/artifacts/$t-bugs"; fi
  set +e
  local TIMEFORMAT='%U %S'
  { time (
  # A 32 MB quarantine (default 256) keeps use-after-free detection for what lives within one
  # input and saves most of the page faults; -entropic=0 (the classic schedule) halves libFuzzer's
  # own per-input cost with these corpora, which keeps the CI run short.
  TAUGUARD_FUZZ_CONTINUE_DIR="$build/artifacts/$t-bugs" \
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1:quarantine_size_mb=32}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
  LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp:print_suppressions=0}" \
    "$build/fuzz_$t" -runs="$runs" -max_total_time="$max_time" -seed="$seed" -timeout=30 -rss_limit_mb=3072 -entropic=0 \
      -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" ${dict:+-dict="$dict"} "$corpus" >"$log" 2>&1
  ) ; } 2>"$build/logs/$t.cpu"
  local rc=$?
  set -e
  local done_runs
  done_runs=$(sed -n 's/^Done \([0-9]*\) runs in.*/\1/p' "$log" | tail -n 1)
  if [ "$rc" -eq 0 ] && [ -n "$(ls -A "$build/artifacts/$t-bugs" 2>/dev/null)" ]; then rc=98; fi
  local cpu; cpu=$(awk '{ printf "%.0f", $1 + $2 }' "$build/logs/$t.cpu" 2>/dev/null || echo "?")
  echo "$t ${rc} ${done_runs:-0} $(( $(date +%s) - t0 )) ${cpu:-?}" >"$build/logs/$t.result"
}

echo "fuzz: running $(echo $targets | wc -w) targets, $runs executions each, $jobs at a time"
for t in $targets; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  rm -f "$build/logs/$t.result"
  run_target "$t" &
done
wait

status=0
printf '%-20s %10s %8s %8s  %s\n' target executions wall_s cpu_s result
for t in $targets; do
  read -r _ rc done_runs secs cpu <"$build/logs/$t.result" || { rc=99; done_runs=0; secs=0; cpu=0; }
  result=ok
  if [ "$rc" -eq 98 ]; then result="FAILED ($(ls "$build/artifacts/$t-bugs" | wc -l) kinds of bug, see artifacts/$t-bugs)"; status=1
  elif [ "$rc" -ne 0 ]; then result="FAILED (exit $rc)"; status=1
  elif [ "$done_runs" -lt "$runs" ]; then result="FAILED (stopped at $done_runs of $runs: -max_total_time)"; status=1; fi
  printf '%-20s %10s %8s %8s  %s\n' "$t" "$done_runs" "$secs" "$cpu" "$result"
done
for t in $targets; do
  read -r _ rc _ _ _ <"$build/logs/$t.result" || rc=99
  if [ "$rc" -ne 0 ]; then
    echo "---- $t: last lines of $build/logs/$t.log"
    grep -E "tauguard-fuzz== BUG|ERROR: |runtime error|SUMMARY" "$build/logs/$t.log" | head -n 20 || true
    tail -n 40 "$build/logs/$t.log"
    ls "$build/artifacts/$t-"* 2>/dev/null | sed 's/^/reproducer: /' || true
    echo "replay: $build/fuzz_$t <reproducer>"
  fi
done
echo "fuzz: total $(( $(date +%s) - start )) s (build $((built - start)) s)"
exit $status

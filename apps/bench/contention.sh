#!/usr/bin/env bash
# grainlab's threads when another process takes a core in the middle of a run.
#
#   apps/bench/contention.sh [--steps S] [--repeats N] [--hog-after SECONDS]
#
# The bench scene (apps/experiments/bench_settled_18k.json, 18k spheres), S steps (default
# 3000), run as a whole process in four ways, N times each (default 2), each on a machine
# where a busy loop starts --hog-after seconds (default 1) after the run and holds a core
# until it ends:
#   1 thread                       --threads 1
#   2 threads, fixed               --threads 2 --fixed-threads  (the team keeps 2 threads)
#   2 threads, following the cores --threads 2                  (the default)
#   2 threads, no hog              --threads 2, nothing else running (the reference)
# Prints each run's wall time and the median of each way, and the CPU model. The start-up
# check (apps/grainlab/busy_machine.cpp) sees an idle machine in all four, so what differs
# is what happens when the hog arrives.
#
# Needs build/bin/grainlab (or GRAINLAB=path) and 2 cores; runs from the repository root.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
steps=3000 repeats=2 hog_after=1
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --hog-after) hog_after=$2; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
grainlab=${GRAINLAB:-$root/build/bin/grainlab}
[ -x "$grainlab" ] || { echo "no grainlab at $grainlab: build it first (README) or set GRAINLAB" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/grainlab-contention.XXXXXX")
trap 'rm -rf "$work"' EXIT

# one run: prints its wall time in seconds
run_one() {  # $1: hog (1/0), then grainlab's options
  local hog=$1; shift
  local t0 t1 hog_pid=""
  t0=$(date +%s.%N)
  env -u OMP_NUM_THREADS -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$grainlab" run apps/experiments/bench_settled_18k.json \
    --out "$work/out" --set "/stages/0/until/steps=$steps" -q "$@" > /dev/null &
  local run_pid=$!
  if [ "$hog" = 1 ]; then
    sleep "$hog_after"
    ( while :; do :; done ) &
    hog_pid=$!
  fi
  wait "$run_pid"
  t1=$(date +%s.%N)
  [ -n "$hog_pid" ] && { kill "$hog_pid"; wait "$hog_pid" 2>/dev/null || true; }
  rm -rf "$work/out"
  python3 -c "print(f'{$t1 - $t0:.2f}')"
}

declare -A times
ways=("1 thread|1|--threads 1" "2 threads, fixed|1|--threads 2 --fixed-threads"
      "2 threads, following the cores|1|--threads 2" "2 threads, no hog|0|--threads 2")
for ((r = 1; r <= repeats; r++)); do
  for w in "${ways[@]}"; do
    IFS='|' read -r name hog opts <<< "$w"
    # shellcheck disable=SC2086
    t=$(run_one "$hog" $opts)
    echo "run $r  $name: $t s"
    times[$name]+="$t "
  done
done
echo
echo "median wall time, $steps steps of the 18k bench scene, a busy loop from ${hog_after} s on:"
for w in "${ways[@]}"; do
  IFS='|' read -r name _ _ <<< "$w"
  python3 - "$name" ${times[$name]} <<'EOF'
import statistics, sys
v = [float(x) for x in sys.argv[2:]]
print(f"  {sys.argv[1]:34s} {statistics.median(v):7.2f} s  ({min(v):.2f}-{max(v):.2f})")
EOF
done
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //') ($(nproc) logical CPUs)"

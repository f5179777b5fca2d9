#!/usr/bin/env bash
# grainlab against LIGGGHTS on the bench scene (apps/bench/settled_18k.csv), side by side.
#
#   apps/bench/compare_liggghts.sh [--scene rolling|norolling] [--pairs N] [--threads T]
#                                  [--steps S] [--max-load L] [--max-wait SECONDS]
#
# Runs N pairs (default 3), the two codes alternated (pair 1 grainlab first, pair 2
# LIGGGHTS first, ...), each as a whole process timed by wall clock (start-up and input
# included). T threads for grainlab (OMP_NUM_THREADS=T) against T ranks for LIGGGHTS
# (mpirun -np T with T slabs in x; T = 1 runs LIGGGHTS without mpirun). Before each pair
# the 1-minute load average is read: above L (default 2.5) it waits 60 s and reads again,
# for at most --max-wait seconds (default 1800) over the whole run, then goes on and says
# so. Prints each run, then each side's median (range) wall time, particle-steps/s
# (particles x steps / wall time), the pairwise time ratio grainlab / LIGGGHTS (median and
# range) and the CPU model; before and after the pairs, what a cache line costs between
# CPUs 0 and 1 (build/bin/core_to_core, next to the grainlab binary, when built).
#
# Needs build/bin/grainlab (or GRAINLAB=path), python3 and LIGGGHTS (`liggghts` or
# `lmp_serial` on PATH, or LIGGGHTS=path; Debian: apt-get install liggghts, and openmpi-bin
# for T > 1). Runs from the repository root, where the experiments' relative CSV path
# (apps/bench/settled_18k.csv) resolves.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"

scene=rolling pairs=3 threads=1 steps=5000 max_load=2.5 max_wait=1800
while [ $# -gt 0 ]; do
  case "$1" in
    --scene) scene=$2; shift 2 ;;
    --pairs) pairs=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --max-load) max_load=$2; shift 2 ;;
    --max-wait) max_wait=$2; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
case "$scene" in
  rolling) exp=apps/experiments/bench_settled_18k.json; lin=apps/bench/in.bench ;;
  norolling) exp=apps/experiments/bench_settled_18k_norolling.json; lin=apps/bench/in.bench_norolling ;;
  *) echo "--scene must be rolling or norolling" >&2; exit 2 ;;
esac

grainlab=${GRAINLAB:-$root/build/bin/grainlab}
[ -x "$grainlab" ] || { echo "no grainlab at $grainlab: build it first (README) or set GRAINLAB" >&2; exit 2; }
lig=${LIGGGHTS:-}
if [ -z "$lig" ]; then
  for b in liggghts lmp_serial; do
    if command -v "$b" >/dev/null; then lig=$(command -v "$b"); break; fi
  done
fi
[ -n "$lig" ] || { echo "no LIGGGHTS binary (liggghts or lmp_serial): apt-get install -y liggghts, or set LIGGGHTS" >&2; exit 2; }
if [ "$threads" -gt 1 ]; then
  command -v mpirun >/dev/null || { echo "--threads $threads needs mpirun (openmpi-bin)" >&2; exit 2; }
  mpi=(mpirun --allow-run-as-root -np "$threads")
else
  mpi=()
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/grainlab-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
python3 apps/bench/make_data.py apps/bench/settled_18k.csv "$work/state.data" >/dev/null
particles=$(($(wc -l < apps/bench/settled_18k.csv) - 1))

now() { date +%s.%N; }
load1() { cut -d' ' -f1 /proc/loadavg; }
waited=0
wait_quiet() {
  while awk -v l="$(load1)" -v m="$max_load" 'BEGIN { exit !(l > m) }'; do
    if [ "$waited" -ge "$max_wait" ]; then
      echo "  (load $(load1) still above $max_load after ${waited} s of waiting: running anyway)"
      return
    fi
    echo "  (load $(load1) above $max_load: waiting 60 s)"
    sleep 60
    waited=$((waited + 60))
  done
}
run_grainlab() {
  local t0 t1
  t0=$(now)
  OMP_NUM_THREADS=$threads "$grainlab" run "$exp" --set "/stages/0/until/steps=$steps" \
    --out "$work/g" -q > "$work/g.out"
  t1=$(now)
  g_wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  g_loop=$(awk '/^particle-steps\/s:/ { v = $2 } END { print v }' "$work/g.out")
}
run_liggghts() {
  local t0 t1
  t0=$(now)
  OMP_NUM_THREADS=1 "${mpi[@]}" "$lig" -var src "$work/state" -var steps "$steps" \
    -var px "$threads" -in "$lin" -log "$work/l.log" -screen none > /dev/null
  t1=$(now)
  l_wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  l_loop=$(awk '/^Loop time/ { v = $4 } END { print v }' "$work/l.log")
}

# the cost of a cache line between CPUs 0 and 1 (build/bin/core_to_core), before and after
# the pairs: what the second thread's gain depends on, and on a VM it changes
c2c=$(dirname "$grainlab")/core_to_core
[ -x "$c2c" ] || c2c=$root/build/bin/core_to_core
core_to_core() { if [ -x "$c2c" ] && [ "$(nproc)" -ge 2 ]; then "$c2c" || true; fi; }
core_to_core
echo "scene $scene ($exp against $lin), $particles particles x $steps steps,"
echo "grainlab $threads thread(s) against LIGGGHTS $threads rank(s), $pairs pairs"
results="$work/results"
: > "$results"
for ((i = 1; i <= pairs; i++)); do
  wait_quiet
  load=$(load1)
  if [ $((i % 2)) -eq 1 ]; then run_grainlab; run_liggghts; else run_liggghts; run_grainlab; fi
  ratio=$(awk -v g="$g_wall" -v l="$l_wall" 'BEGIN { printf "%.3f", g / l }')
  printf "pair %d (load %s): grainlab %s s (loop %s particle-steps/s), LIGGGHTS %s s (loop %s s), ratio %s\n" \
    "$i" "$load" "$g_wall" "$g_loop" "$l_wall" "$l_loop" "$ratio"
  echo "$g_wall $l_wall $ratio $load" >> "$results"
done

python3 - "$results" "$particles" "$steps" <<'EOF'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
ps = int(sys.argv[2]) * int(sys.argv[3])
def stat(v):
    return f"{statistics.median(v):.2f} s ({min(v):.2f}-{max(v):.2f})"
g = [r[0] for r in rows]; l = [r[1] for r in rows]; q = [r[2] for r in rows]
print(f"grainlab wall time: {stat(g)}, {ps / statistics.median(g):.3g} particle-steps/s")
print(f"LIGGGHTS wall time: {stat(l)}, {ps / statistics.median(l):.3g} particle-steps/s")
print(f"time ratio grainlab / LIGGGHTS: {statistics.median(q):.3f} ({min(q):.3f}-{max(q):.3f}), "
      f"throughput {1 / statistics.median(q):.2f} x")
print(f"1-minute load before the pairs: {min(r[3] for r in rows):.2f}-{max(r[3] for r in rows):.2f}")
EOF
core_to_core
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) logical CPU(s) available"
echo "$("$grainlab" --version) ${GRAINLAB_SIMD:+(GRAINLAB_SIMD=$GRAINLAB_SIMD)}"

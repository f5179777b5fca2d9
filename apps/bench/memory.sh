#!/usr/bin/env bash
# Memory and throughput of `grainlab run` at 18,000 and 1,000,000 particles (docs/performance.md,
# "Memory and size"): fcc lattices of equal 1 mm spheres (generator/lattice), one thread.
#
#   apps/bench/memory.sh [--sizes "18k 1m"] [--steps-18k N] [--steps-1m N] [--work DIR]
#
# For each size (apps/experiments/memory_lattice_<size>.json) it runs, each as a whole process
# under /usr/bin/time -v (peak resident set size), Hertz-Mindlin (hm) and Hertz-Mindlin +
# EPSD rolling (hm+roll):
#   spacing 1.2    no neighbour within the skin: no Verlet candidate, no contact
#   spacing 1.05   every nearest neighbour a Verlet candidate (gap 0.05 d < skin 0.1 d), none touching
#   spacing 0.999  every nearest neighbour touching (6 contacts per particle in the bulk)
# each after N steps, and with hm at 1.2 and 0.999 after 0 steps (generation, set-up and the
# end-of-stage output only), and one tiny run
# (one fcc cell, 4 particles) for the fixed cost of the process. From the peak RSS:
#   bytes/particle  = (RSS[spacing 1.2] - RSS[tiny]) / particles
#   bytes/candidate = (RSS[1.05] - RSS[1.2]) / candidate pairs
#   bytes/contact   = (RSS[0.999] - RSS[1.2]) / contacts   (a contact is also a candidate)
# and the loop throughput (particle-steps/s, grainlab's last line). grainlab's own account of
# its arrays ("engine arrays (MB)", logged at the stage's end) is shown beside it.
# Needs build/bin/grainlab (or GRAINLAB=path) with its plugins built, python3 and GNU
# time. The 1e6 runs peak at up to 3.0 GB each (17 processes, ~7 min on a 2-core AMD EPYC).
# Prints the tables; the logs stay in --work (the run folders are removed).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"

sizes="18k 1m" steps_18k=500 steps_1m=300 work=/tmp/grainlab_memory
while [ $# -gt 0 ]; do
  case "$1" in
    --sizes) sizes=$2; shift 2 ;;
    --steps-18k) steps_18k=$2; shift 2 ;;
    --steps-1m) steps_1m=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
grainlab="${GRAINLAB:-$root/build/bin/grainlab}"
[ -x "$grainlab" ] || { echo "no $grainlab: build first (cmake --build build --target grainlab)" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "needs GNU time (/usr/bin/time; Debian: apt-get install time)" >&2; exit 1; }
export OMP_NUM_THREADS=1
mkdir -p "$work"

hm='["lattice","hertz"]'
roll='["lattice","hertz","rolling"]'
# run LABEL EXPERIMENT STEPS SPACING COMPONENTS [extra --set ...]
run() {
  local label=$1 exp=$2 steps=$3 spacing=$4 comps=$5
  shift 5
  rm -rf "$work/$label.out"
  /usr/bin/time -v -o "$work/$label.time" "$grainlab" run "$exp" --out "$work/$label.out" --threads 1 \
    --set "/stages/0/until/steps=$steps" --set "/components/0/params/spacing=$spacing" \
    --set "/stages/0/components=$comps" "$@" > "$work/$label.log" 2>&1 ||
    { echo "run $label failed: $work/$label.log" >&2; tail -5 "$work/$label.log" >&2; exit 1; }
  echo "$label $(grep 'Maximum resident' "$work/$label.time" | awk '{print $NF}') kB, $(tail -1 "$work/$label.log")" >&2
  rm -rf "$work/$label.out"
}

labels=()
run tiny apps/experiments/memory_lattice_18k.json "$steps_18k" 1.2 "$hm" --set '/components/0/params/count=[1,1,1]'
for size in $sizes; do
  exp=apps/experiments/memory_lattice_$size.json
  case $size in 18k) n=$steps_18k ;; 1m) n=$steps_1m ;; *) echo "size 18k or 1m" >&2; exit 2 ;; esac
  run "${size}_hm_s1.2_0" "$exp" 0 1.2 "$hm"
  run "${size}_hm_s0.999_0" "$exp" 0 0.999 "$hm"
  for m in hm roll; do
    comps=$hm; [ $m = roll ] && comps=$roll
    for sp in 1.2 1.05 0.999; do run "${size}_${m}_s${sp}_${n}" "$exp" "$n" "$sp" "$comps"; done
  done
  labels+=("$size:$n")
done

python3 - "$work" "${labels[@]}" <<'PY'
import re, sys
work, sets = sys.argv[1], sys.argv[2:]
def read(label):
    t = open(f"{work}/{label}.time").read()
    log = open(f"{work}/{label}.log").read()
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) * 1024
    wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", t).group(1)
    m = re.search(r"candidate pairs (\d+), contacts (\d+) \+ (\d+) on walls", log)
    pst = re.findall(r"particle-steps/s: (\S+)", log)
    arr = re.findall(r"engine arrays \(MB\): (.*); peak RSS", log)
    return dict(rss=rss, wall=wall, cand=int(m.group(1)), contacts=int(m.group(2)),
                wallc=int(m.group(3)), pst=float(pst[-1]) if pst else 0.0, arrays=arr[-1] if arr else "")
tiny = read("tiny")
print(f"fixed cost (4 particles): peak RSS {tiny['rss']/1e6:.1f} MB")
print()
print("| size | models | spacing | steps | candidates | contacts | peak RSS MB | particle-steps/s | engine arrays (MB) |")
print("|---|---|---|---|---|---|---|---|---|")
rows = []
for s in sets:
    size, n = s.split(":")
    N = {"18k": 18000, "1m": 1000000}[size]
    for label, m, sp, st in [(f"{size}_hm_s1.2_0", "hm", "1.2", "0"), (f"{size}_hm_s0.999_0", "hm", "0.999", "0")] + \
            [(f"{size}_{m}_s{sp}_{n}", m, sp, n) for m in ("hm", "roll") for sp in ("1.2", "1.05", "0.999")]:
        r = read(label)
        pst = f"{r['pst']:.3g}" if st != "0" else "-"
        print(f"| {N:,} | {'hm' if m == 'hm' else 'hm+roll'} | {sp} | {st} | {r['cand']:,} | {r['contacts']:,} | "
              f"{r['rss']/1e6:.1f} | {pst} | {r['arrays']} |")
    rows.append((size, n, N))
print()
print("| size | models | steps | bytes/particle | bytes/candidate | bytes/contact | particle-steps/s, no contacts | particle-steps/s, 0.999 |")
print("|---|---|---|---|---|---|---|---|")
for size, n, N in rows:
    for m in ("hm", "roll"):
        a, b, c = (read(f"{size}_{m}_s{sp}_{n}") for sp in ("1.2", "1.05", "0.999"))
        bp = (a["rss"] - tiny["rss"]) / N
        bcand = (b["rss"] - a["rss"]) / b["cand"] if b["cand"] else float("nan")
        bc = (c["rss"] - a["rss"]) / c["contacts"] if c["contacts"] else float("nan")
        print(f"| {N:,} | {'hm' if m == 'hm' else 'hm+roll'} | {n} | {bp:.0f} | {bcand:.0f} | {bc:.0f} | "
              f"{a['pst']:.3g} | {c['pst']:.3g} |")
PY
grep -m1 "model name" /proc/cpuinfo | sed 's/^/CPU: /; s/\t//g'

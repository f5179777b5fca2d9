#!/usr/bin/env bash
# The tiny sweep through a real one-node Slurm (slurm_single_node.sh): `grainlab sweep
# --slurm --wait` must give summary.json rows equal to the local pool's in every
# deterministic field (label, state, exit code, steps, end metrics; wall time, RSS and host
# excepted); a resubmission has nothing to run; --status reports a held array as pending
# (exit 3, squeue's PENDING) and, once released and run, as done (exit 0). Exit 77 (skip) when the cluster cannot be started here.
#   test_sweep_slurm.sh GRAINLAB SOURCE_DIR WORK_DIR
set -uo pipefail
GRAINLAB=$1 SRC=$2 WORK=$3
STATE=$WORK/slurm_state
rm -rf "$WORK/local" "$WORK/slurm" "$WORK/held"
mkdir -p "$WORK"
DOC=$SRC/tests/sweep/tiny_drag_fluid.json
CSV="--set /components/0/params/file=$SRC/tests/sweep/tiny_lattice.csv"

start_out=$(bash "$SRC/tests/sweep/slurm_single_node.sh" start "$STATE")
rc=$?
[ $rc -eq 77 ] && { echo "SKIP: no Slurm cluster here"; exit 77; }
[ $rc -eq 0 ] || { echo "FAIL: slurm_single_node.sh start exited $rc"; exit 1; }
trap 'bash "$SRC/tests/sweep/slurm_single_node.sh" stop "$STATE"' EXIT
eval "$start_out"   # export SLURM_CONF=...
echo "cluster up: SLURM_CONF=$SLURM_CONF"

t0=$(date +%s.%N)
"$GRAINLAB" sweep "$DOC" $CSV --out "$WORK/local" --jobs 2 --threads 1 --quiet || { echo "FAIL: local sweep"; exit 1; }
t1=$(date +%s.%N)
"$GRAINLAB" sweep "$DOC" $CSV --out "$WORK/slurm" --slurm --cpus-per-task 1 --time 00:10:00 --wait
rc=$?
t2=$(date +%s.%N)
echo "local $(awk -v a=$t0 -v b=$t1 'BEGIN{print b-a}') s, slurm $(awk -v a=$t1 -v b=$t2 'BEGIN{print b-a}') s"
[ $rc -eq 0 ] || { echo "FAIL: slurm sweep exited $rc"; cat "$WORK"/slurm/slurm/*.out 2>/dev/null | tail -20; exit 1; }
grep -q '#SBATCH --array=0,1,2,3' "$WORK/slurm/slurm/sweep.sbatch" || { echo "FAIL: array line"; exit 1; }

# --status on the finished folder: all done, exit 0
"$GRAINLAB" sweep "$WORK/slurm" --status >/dev/null || { echo "FAIL: --status after the job"; exit 1; }
# submitting again: nothing left to run
# (output captured first: grep -q closing the pipe early would SIGPIPE grainlab under pipefail)
again=$("$GRAINLAB" sweep "$DOC" $CSV --out "$WORK/slurm" --slurm); rc=$?
[ $rc -eq 0 ] && grep -q "nothing to submit" <<<"$again" || { echo "FAIL: resubmit (exit $rc)"; echo "$again"; exit 1; }

# --status while the array waits in the queue (held: --sbatch-arg reaches the script), then
# after it is released and has run
held=$("$GRAINLAB" sweep "$DOC" $CSV --out "$WORK/held" --slurm --sbatch-arg=--hold --quiet)
job=$(sed -n 's/^submitted Slurm job \([0-9]*\).*/\1/p' <<<"$held")
[ -n "$job" ] || { echo "FAIL: no job id in: $held"; exit 1; }
grep -q -- '^#SBATCH --hold$' "$WORK/held/slurm/sweep.sbatch" || { echo "FAIL: --sbatch-arg not in the script"; exit 1; }
st=$("$GRAINLAB" sweep "$WORK/held" --status); rc=$?
[ $rc -eq 3 ] && grep -q 'pending/running (PENDING)' <<<"$st" || { echo "FAIL: --status of a held job: exit $rc"; echo "$st"; exit 1; }
scontrol release "$job" || { echo "FAIL: scontrol release $job"; exit 1; }
for _ in $(seq 1 120); do
  "$GRAINLAB" sweep "$WORK/held" --status >/dev/null; rc=$?
  [ $rc -eq 3 ] || break
  sleep 1
done
[ $rc -eq 0 ] || { echo "FAIL: --status after the release: exit $rc"; exit 1; }
echo "--status: held job $job pending (exit 3), after release done (exit 0)"

python3 - "$WORK/local/summary.json" "$WORK/slurm/summary.json" "$WORK/slurm/sweep.json" <<'PY' || exit 1
import json, sys
local, slurm, manifest = (json.load(open(p)) for p in sys.argv[1:])
keys = ["index", "label", "folder", "state", "exit_code", "steps", "end"]
lr, sr = local["variants"], slurm["variants"]
assert len(lr) == len(sr) == 4, (len(lr), len(sr))
for a, b in zip(lr, sr):
    for k in keys:
        assert a.get(k) == b.get(k), f"{a['label']}: {k}: local {a.get(k)} != slurm {b.get(k)}"
    assert a["state"] == "done" and a["steps"] == 10000 and len(a["end"]) == 3, a
assert len(manifest["slurm_jobs"]) == 1, manifest["slurm_jobs"]
print("slurm rows equal the local rows in", keys, "for", len(lr), "variants; job", manifest["slurm_jobs"][0])
PY
echo PASS

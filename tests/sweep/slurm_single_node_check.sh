#!/usr/bin/env bash
# Checks slurm_single_node.sh for real: start, a 4-task job array on 2 CPUs (two tasks overlap),
# what squeue says of a finished job, stop, a restart in a fresh folder, and no daemon left.
# Exit 0 passed, 1 failed, 77 skipped (cannot run Slurm here).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
S=$here/slurm_single_node.sh
base=$(mktemp -d /tmp/slurm-check.XXXXXX)
A=$base/a; B=$base/b
fail() { echo "FAIL: $*" >&2; bash "$S" stop "$A"; bash "$S" stop "$B"; exit 1; }
now() { date +%s.%N; }
dt() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", b-a}'; }

t=$(now); out=$(bash "$S" start "$A"); rc=$?
[ $rc -eq 77 ] && { echo "SKIP: cannot run Slurm here"; exit 77; }
[ $rc -eq 0 ] || fail "start exited $rc"
echo "start: $(dt "$t" "$(now)") s"
[ "$out" = "export SLURM_CONF=$A/slurm.conf" ] || fail "start printed '$out'"
eval "$out"

cat >"$A/array.sh" <<EOF
#!/bin/bash
#SBATCH --array=0-3 --cpus-per-task=1 --output=$A/out_%A_%a.txt
echo "\$SLURM_ARRAY_TASK_ID \$(hostname) \$(date +%s.%N)"
sleep 2
date +%s.%N
EOF
t=$(now)
job=$(sbatch --parsable "$A/array.sh") || fail "sbatch failed"
for _ in $(seq 1 120); do
  [ -z "$(squeue -h -j "$job" -r -o '%K %T')" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$job" -r -o '%K %T')" ] || fail "array $job still queued after 60 s"
echo "array of 4 x 2 s on 2 CPUs: $(dt "$t" "$(now)") s from sbatch to an empty squeue"
starts=(); ends=()
for i in 0 1 2 3; do
  f=$A/out_${job}_$i.txt
  [ -f "$f" ] || fail "missing $f"
  read -r id host st <"$f"
  en=$(sed -n 2p "$f")
  [ "$id" = "$i" ] && [ "$host" = "$(hostname)" ] || fail "$f says '$id $host'"
  starts+=("$st"); ends+=("$en")
  echo "  task $i: start $(dt "$t" "$st") s, end $(dt "$t" "$en") s"
done
overlap=0
for i in 0 1 2 3; do for j in 0 1 2 3; do
  [ $i -lt $j ] || continue
  awk -v a="${starts[$i]}" -v b="${ends[$i]}" -v c="${starts[$j]}" -v d="${ends[$j]}" \
    'BEGIN{exit !(a < d && c < b)}' && overlap=1
done; done
[ $overlap -eq 1 ] || fail "no two tasks overlapped in time"
echo "two tasks overlapped: yes"
echo "squeue -h -j $job -r (finished, default states): '$(squeue -h -j "$job" -r -o '%K %T')'"
echo "squeue -h -t all -j $job -r: $(squeue -h -t all -j "$job" -r -o '%K %T' | sort | tr '\n' ' ')"
sacct -j "$job" >/dev/null 2>&1 && echo "note: sacct works" || echo "sacct: fails (accounting off), as expected"

t=$(now); bash "$S" stop "$A" || fail "stop failed"; echo "stop: $(dt "$t" "$(now)") s"
t=$(now); out=$(bash "$S" start "$B") || fail "restart in a fresh folder failed"
echo "restart: $(dt "$t" "$(now)") s"
eval "$out"
sinfo -h -o '%P %a %D %T' >&2
bash "$S" stop "$B" || fail "second stop failed"
bash "$S" stop "$B" || fail "repeated stop failed"
sleep 0.5
left=$(grep -lzxE "GRAINLAB_SLURM_STATE_DIR=$base/.*" /proc/[0-9]*/environ 2>/dev/null)
[ -z "$left" ] || fail "processes left: $left"
rm -rf "$base"
echo PASS

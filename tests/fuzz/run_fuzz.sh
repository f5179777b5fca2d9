#!/bin/bash
# Fuzzes each target for a bounded time with libFuzzer, ASan and UBSan.
# usage: tests/fuzz/run_fuzz.sh [seconds per target, default 60] [build folder, default build-fuzz]
# Configures a clang build (-DGRAINLAB_FUZZ=ON) in its own folder, builds the two targets and
# the plugins the seeds use, then runs each on a working corpus (<build>/corpus/<target>,
# grown from tests/fuzz/seeds/<target>). A finding is written to <build>/findings/<target>/
# (emptied at the start of each run) and makes the script exit 1: minimise it
# (-minimize_crash=1), fix the code, and commit the reproducer to tests/fuzz/seeds/<target>/
# so the replay test (ctest -R fuzz_) keeps it fixed.
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
secs=${1:-60}
build=${2:-$src/build-fuzz}
mkdir -p "$build"
build=$(cd "$build" && pwd)
echo "== configure $build (clang, -DGRAINLAB_FUZZ=ON)"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINLAB_FUZZ=ON \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang > "$build/configure.log"
# Real plugins the seed documents name, so validation reaches their declarations.
# (The others are left out to keep the sanitized build short; their names are then unknown
# plugins to the validation, which is still checked.)
plugins=(grainlab_contact_hertz_mindlin grainlab_generator_random_loose grainlab_sink_time_series)
echo "== build fuzz_document fuzz_checkpoint ${plugins[*]}"
cmake --build "$build" -j2 --target fuzz_document fuzz_checkpoint "${plugins[@]}" > "$build/build.log" 2>&1
export GRAINLAB_PLUGIN_PATH=$build/lib/grainlab/plugins
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in document checkpoint; do
  corpus=$build/corpus/$t findings=$build/findings/$t
  rm -rf "$findings"  # this run's findings only (commit earlier ones as reproducers first)
  mkdir -p "$corpus" "$findings"
  dict=()
  [ -f "$src/tests/fuzz/$t.dict" ] && dict=(-dict="$src/tests/fuzz/$t.dict")
  echo "== fuzz_$t for $secs s (log: $build/fuzz_$t.log)"
  set +e
  # -fork=1 with -ignore_*: keep fuzzing after a finding, so one run reports them all
  "$build/tests/fuzz/fuzz_$t" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    -max_total_time="$secs" -timeout=20 -rss_limit_mb=4096 \
    -artifact_prefix="$findings/" "${dict[@]}" "$corpus" "$src/tests/fuzz/seeds/$t" > "$build/fuzz_$t.log" 2>&1
  rc=$?
  set -e
  grep -E "^#[0-9]+" "$build/fuzz_$t.log" | tail -1 || true  # executions, coverage, corpus at the end
  grep -E "^(==[0-9]+==ERROR|SUMMARY|.*runtime error)" "$build/fuzz_$t.log" | sort | uniq -c || true
  if [ $rc -ne 0 ] || [ -n "$(ls -A "$findings")" ]; then
    echo "fuzz_$t: FINDINGS in $findings (exit $rc):"
    ls -l "$findings"
    grep -E "^(INFO: Seed|==[0-9]+==ERROR|SUMMARY)|runtime error|#[0-9]+ 0x" "$build/fuzz_$t.log" | head -n 60 || true
    status=1
  else
    echo "fuzz_$t: no findings"
  fi
done
exit $status

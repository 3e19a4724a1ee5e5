#!/usr/bin/env bash
# Builds the libFuzzer targets (SEAL_FUZZ, clang, ASan + UBSan) in build-fuzz and runs each for
# FUZZ_SECONDS on a scratch copy of its seeds (tests/fuzz/corpus/<target>), then prints one row
# per target: executions, exec/s, corpus size and crashes (inputs under build-fuzz/artifacts).
# Usage: tools/fuzz.sh [target...]   (default: every target; names without the fuzz_ prefix)
# Environment: FUZZ_SECONDS (60), FUZZ_RUNS (unset: no bound), FUZZ_SEED (1; 0 draws one),
#              FUZZ_BUILD_DIR (build-fuzz), JOBS (nproc), FUZZ_ARGS (extra libFuzzer flags).
# Exits 1 when any target crashed.
# Each target starts from a fresh copy of its checked-in seeds, so a CI pass explores the same
# neighbourhood as any local run with the same seed; it is not a replay (coverage and timing
# vary between runs), so the way to keep CI green is local runs from the seeds, several seeds,
# much longer than CI's. FUZZ_RUNS bounds a run by count, FUZZ_SECONDS by time (first wins).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${FUZZ_SECONDS:-60}
seed=${FUZZ_SEED:-1}
build=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${JOBS:-$(nproc)}
all=(scenario sweep link_profile weather_preset closed_loop_config spd_json image wire sweep_results)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

if [ ! -f "$build/CMakeCache.txt" ]; then
  launcher=()
  if command -v ccache > /dev/null; then
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  CC=clang CXX=clang++ cmake -S . -B "$build" -DSEAL_FUZZ=ON -DSEAL_BUILD_TESTS=OFF "${launcher[@]}"
fi
build_targets=()
for t in "${targets[@]}"; do build_targets+=(--target "fuzz_$t"); done
cmake --build "$build" -j "$jobs" "${build_targets[@]}"

# UBSan and ASan reports abort the input (libFuzzer saves it as a crash artifact).
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

rows=()
failed=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  log="$build/logs/$t.log"
  rm -rf "$corpus"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  cp tests/fuzz/corpus/"$t"/* "$corpus"/ 2> /dev/null || true
  dict=()
  [ -f "tests/fuzz/dict/$t.dict" ] && dict=(-dict="tests/fuzz/dict/$t.dict")
  before=$(find "$artifacts" -type f | wc -l)
  bound=(-max_total_time="$seconds")
  [ -n "${FUZZ_RUNS:-}" ] && bound+=(-runs="$FUZZ_RUNS")
  echo "fuzz: $t for ${seconds}s${FUZZ_RUNS:+ or $FUZZ_RUNS runs}, seed $seed (log $log)"
  # -timeout: an input slower than 10 s is a hang; -rss_limit_mb: one over 2 GiB an OOM.
  started=$SECONDS
  set +e
  "$build/bin/fuzz_$t" "$corpus" "${dict[@]}" "${bound[@]}" -seed="$seed" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" ${FUZZ_ARGS:-} \
    > "$log" 2>&1
  rc=$?
  set -e
  took=$((SECONDS - started))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  crashes=$(($(find "$artifacts" -type f | wc -l) - before))
  [ "$rc" -ne 0 ] && [ "$crashes" -eq 0 ] && crashes=1  # died without writing an artifact
  [ "$crashes" -gt 0 ] && failed=1
  rows+=("$(printf '%-20s %8s %12s %10s %8s %8s' "$t" "$took" "${execs:-?}" "${rate:-?}" \
    "$(find "$corpus" -type f | wc -l)" "$crashes")")
  if [ "$crashes" -gt 0 ]; then
    grep -m1 -E 'ERROR: |runtime error|SUMMARY|terminate called' "$log" || true
    echo "fuzz: $t crashed; inputs in $artifacts, log $log"
  fi
done

printf '\n%-20s %8s %12s %10s %8s %8s\n' target seconds executions exec/s corpus crashes
printf '%s\n' "${rows[@]}"
exit "$failed"

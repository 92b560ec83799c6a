#!/usr/bin/env bash
# Builds the libFuzzer targets (the "fuzz" preset: clang, ASan+UBSan) and runs each one
# for a bounded time on a copy of its seed corpus. CI runs the short smoke run:
#   bash tests/fuzz/run_fuzz.sh                  # 25 s per target (about 3 minutes)
#   CI=true bash tests/fuzz/run_fuzz.sh          # CI: fixed seed and input count per target
# A longer run (docs/ROBUSTNESS.md), e.g. 10 minutes per target on all cores:
#   FUZZ_SECONDS=600 FUZZ_JOBS=$(nproc) bash tests/fuzz/run_fuzz.sh
#   FUZZ_TARGETS="render scene" FUZZ_SECONDS=3600 bash tests/fuzz/run_fuzz.sh
# Environment: FUZZ_BUILD_DIR (default build/fuzz), FUZZ_SECONDS, FUZZ_JOBS (parallel
# fuzzing processes per target), FUZZ_TARGETS (default: all), FUZZ_NO_BUILD=1.
# Timed runs also seed the model targets with every file of their format of at most 64 KB
# from Debian's assimp-testmodels (/usr/share/assimp/models) when it is installed; the
# CI smoke run keeps to the checked-in seeds, so that its verdict does not depend on the
# machine. The grown corpora and any crash reproducers stay in $FUZZ_BUILD_DIR/fuzz-work/; the
# script exits non-zero when a target finds a crash, and names the reproducer. Replay
# one with: $FUZZ_BUILD_DIR/tests/fuzz/fuzz_<target> <file>.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD="${FUZZ_BUILD_DIR:-build/fuzz}"
SECONDS_PER_TARGET="${FUZZ_SECONDS:-25}"
JOBS="${FUZZ_JOBS:-1}"
TARGETS="${FUZZ_TARGETS:-obj ply stl gltf scene render}"
# Under CI (CI=true) without FUZZ_SECONDS: the deterministic smoke run (fixed seed and
# input count per target); otherwise a timed run.
DETERMINISTIC=0
if [ "${CI:-}" = true ] && [ -z "${FUZZ_SECONDS:-}" ]; then DETERMINISTIC=1; fi

if [ "${FUZZ_NO_BUILD:-0}" != 1 ]; then
  cmake --preset fuzz -B "$BUILD" >/dev/null
  cmake --build "$BUILD" -j"$(nproc)" --target $(for t in $TARGETS; do echo "fuzz_$t"; done)
fi

# Absolute, because the fork mode (FUZZ_JOBS > 1) runs in the work directory and the
# artifact prefix, corpus and binary must still name the same places.
WORK="$(realpath -m "$BUILD/fuzz-work")"
mkdir -p "$WORK"
ASSIMP_MODELS=/usr/share/assimp/models
# detect_leaks=0: assimp keeps some allocations for the life of the process (its
# importer registry); a leak is not what this run looks for, and LeakSanitizer's exit
# at the end would turn every run into a failure.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for t in $TARGETS; do
  bin="$(realpath -m "$BUILD/tests/fuzz/fuzz_$t")"
  corpus="$WORK/corpus_$t"
  rm -rf "$WORK/crashes_$t"; mkdir -p "$corpus" "$WORK/crashes_$t"
  cp -n tests/fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
  case $t in
    obj) exts="obj" ;; ply) exts="ply" ;; stl) exts="stl" ;; gltf) exts="gltf glb" ;; *) exts="" ;;
  esac
  extra=0
  if [ "$DETERMINISTIC" = 0 ] && [ -n "$exts" ] && [ -d "$ASSIMP_MODELS" ]; then
    for ext in $exts; do
      while IFS= read -r -d '' f; do
        # One flat name per file: the path below the models directory, / as _.
        name="assimp-all_$(echo "${f#"$ASSIMP_MODELS"/}" | tr '/ ' '__')"
        [ -e "$corpus/$name" ] || { cp "$f" "$corpus/$name"; extra=$((extra + 1)); }
      done < <(find "$ASSIMP_MODELS" -type f -iname "*.$ext" -size -65537c -print0)
    done
  fi
  log="$WORK/fuzz_$t.log"
  echo "== fuzz_$t: $([ "$DETERMINISTIC" = 1 ] && echo "fixed seed and input count" || echo "${SECONDS_PER_TARGET}s"), $JOBS job(s), seeds $(ls tests/fuzz/corpus/"$t" | wc -l)$([ "$extra" -gt 0 ] && echo " + $extra new from assimp-testmodels")"
  args=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1
        -artifact_prefix="$WORK/crashes_$t/")
  if [ "$DETERMINISTIC" = 1 ]; then
    # CI: a fixed seed and a fixed number of inputs, so a run's verdict is reproducible and
    # a commit cannot fail CI by luck; exploring new ground is the job of timed runs.
    case $t in
      obj) runs=150 ;;
      ply | stl | gltf) runs=3000 ;;
      *) runs=6000 ;;
    esac
    args+=(-seed=1 -runs="$runs")
  else
    args+=(-max_total_time="$SECONDS_PER_TARGET")
  fi
  status=0
  if [ "$JOBS" -gt 1 ]; then
    # The fork mode writes a log per job into the current directory: run it in $WORK.
    (cd "$WORK" && "$bin" "${args[@]}" -fork="$JOBS" -ignore_crashes=1 "$corpus") >"$log" 2>&1 || status=$?
  else
    "$bin" "${args[@]}" "$corpus" >"$log" 2>&1 || status=$?
  fi
  grep -E "^(#[0-9]+ +DONE|Done [0-9]+ runs|stat::number_of_executed_units|stat::peak_rss_mb)" "$log" | sed 's/^/   /' || true
  # The fork mode prints no final stats: its last status line (executions, coverage, and
  # the OOMs, timeouts and crashes the jobs met).
  if [ "$JOBS" -gt 1 ]; then
    last=$(grep -E "^#[0-9]+: cov:" "$log" | tail -n1 || true)
    echo "   $last"
    # A job's OOM or timeout is a finding too (the fork mode goes on after it).
    if echo "$last" | grep -qE "oom/timeout/crash: [0-9]+/[0-9]+/[0-9]+" &&
      ! echo "$last" | grep -qE "oom/timeout/crash: 0/0/0"; then
      status=1
    fi
  fi
  crashes=$(find "$WORK/crashes_$t" -type f | wc -l)
  if [ "$status" -ne 0 ] || [ "$crashes" -gt 0 ]; then
    echo "   FAILED (status $status); reproducers:"; find "$WORK/crashes_$t" -type f | sed 's/^/     /'
    grep -m1 -A12 -E "ERROR: |runtime error|SUMMARY|deadly signal" "$log" | sed 's/^/     /' || true
    failed+=("$t")
  fi
done
if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzzing found problems in: ${failed[*]} (logs in $WORK)"
  exit 1
fi
echo "fuzzing: no crashes"

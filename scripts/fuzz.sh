#!/usr/bin/env bash
# Fuzzes hem with libFuzzer under AddressSanitizer + UBSan: builds the preset fuzz (clang) and
# runs every target of tests/fuzz (or those named) for SECONDS each, HEM_FUZZ_JOBS of them at a
# time (default 1).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     SECONDS defaults to 600
#
# scripts/test.sh does not fuzz: its sanitizer build replays every target on its seeds
# (<target>_replay, tests/fuzz/replay_main.cpp). Seeds worth keeping go into the corpus
# below, and so into that replay.
#
# Each target starts from its checked-in seeds (tests/fuzz/corpus/<target>, left as they are)
# and what it has found before (build/fuzz/corpus/<target>, where new inputs go). Crashes,
# sanitizer reports, violated invariants, timeouts and memory blow-ups are saved as
# build/fuzz/findings/<target>/crash-*, timeout-*, oom-*, leak-*; the script then fails.
#
#   reproduce:  build/fuzz/<target> build/fuzz/findings/<target>/crash-...
#   minimise:   build/fuzz/<target> -minimize_crash=1 -runs=100000 crash-...
#   keep new coverage as seeds (small files only, the corpus stays well under 1 MB):
#               build/fuzz/<target> -merge=1 tests/fuzz/corpus/<target> build/fuzz/corpus/<target>
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-600}
shift || true
targets=("$@")
((${#targets[@]})) ||
  targets=(fuzz_timeseries_csv fuzz_frf_csv fuzz_rig_import fuzz_either_csv fuzz_params_json
           fuzz_http_request fuzz_csv_upload fuzz_request_head)

jobs=${HEM_FUZZ_JOBS:-1}

scripts/setup.sh --fuzz >/dev/null  # clang and libFuzzer, if missing
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

# The dictionary of each target: tokens libFuzzer would take long to guess.
declare -A dictionary=(
  [fuzz_timeseries_csv]=csv [fuzz_frf_csv]=csv [fuzz_rig_import]=csv [fuzz_either_csv]=csv
  [fuzz_csv_upload]=csv
  [fuzz_params_json]=json [fuzz_http_request]=http [fuzz_request_head]=http
)
# The REST targets' server folders (SQLite file, web root): a crashed target leaves its own.
export TMPDIR=$PWD/build/fuzz/tmp
mkdir -p "$TMPDIR"
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# One target for SECONDS; its summary and any finding go to build/fuzz/<target>.summary.
fuzz_one() {
  local target=$1 status=0
  local corpus=build/fuzz/corpus/$target findings=build/fuzz/findings/$target
  local log=build/fuzz/$target.log summary=build/fuzz/$target.summary
  mkdir -p "$corpus" "$findings"
  # -timeout: a single input taking longer is a finding (the server's timeouts are 10 s);
  # -rss_limit_mb: a blow-up is a finding well before the machine swaps.
  "build/fuzz/$target" "$corpus" "tests/fuzz/corpus/$target" \
    -dict="tests/fuzz/${dictionary[$target]}.dict" -max_total_time="$seconds" -max_len=32768 \
    -timeout=20 -rss_limit_mb=2048 -artifact_prefix="$findings/" -print_final_stats=1 \
    >"$log" 2>&1 || status=$?
  local runs rate
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  {
    echo "$target: ${runs:-?} inputs, ${rate:-?}/s, corpus $(find "$corpus" -type f | wc -l) files"
    if ((status != 0)); then
      grep -E "ERROR: |runtime error|invariant violated|HTTP [0-9]+:|Test unit written" "$log" |
        head -20 || true
      echo "$target: FOUND A BUG (exit $status); full log $log, input in $findings/"
    fi
  } >"$summary"
  return "$status"
}

failed=() running=()
report() {  # prints the summary of the oldest running target once it has ended
  local target=${running[0]}
  running=("${running[@]:1}")
  wait "${pids[$target]}" || failed+=("$target")
  cat "build/fuzz/$target.summary"
}
declare -A pids=()
for target in "${targets[@]}"; do
  echo "== fuzz $target (${seconds}s)"
  fuzz_one "$target" &
  pids[$target]=$!
  running+=("$target")
  ((${#running[@]} < jobs)) || report
done
while ((${#running[@]})); do report; done
if ((${#failed[@]})); then
  echo "fuzz: findings in ${failed[*]}"
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, no findings"

#!/usr/bin/env bash
# Sets up, builds the release and the AddressSanitizer + UBSan presets, checks formatting, runs
# the benchmarks briefly (each printed with its baseline; the Table 3 sweep beside its NumPy
# peer) and every test in both builds. The sanitizer build's tests include each fuzz target
# replayed on its seeds (tests/fuzz); fuzzing itself is scripts/fuzz.sh (clang's libFuzzer),
# which is not part of this run: clang's build of the libraries was a sixth of its CPU time.
# Each phase ends with its wall and CPU time.
#
# The sanitizer build runs in the background at a low priority while the release phases run:
# they leave much of the two cores idle (single-threaded benchmarks, the browser tests, the tail
# of ctest), and the build takes what they leave. Its output is build/asan-build.log, printed if
# it fails.
set -euo pipefail
cd "$(dirname "$0")/.."

# Runs a phase (a command) and prints "== <name>: <wall> s wall, <cpu> s CPU" after it.
phase() {
  local name=$1 TIMEFORMAT="== $1: %R s wall, %U s user + %S s sys CPU"
  shift
  echo "== $name"
  time "$@"
}

phase "setup and the release build" scripts/setup.sh --tests

echo "== the sanitizer build (background, log build/asan-build.log)"
mkdir -p build
# Its own process group (setsid), so that it ends with the script if a release phase fails.
setsid bash -c 'TIMEFORMAT="== the sanitizer build: %R s wall, %U s user + %S s sys CPU"
  time { cmake --preset asan >/dev/null && nice -n 10 cmake --build --preset asan; }' \
  >build/asan-build.log 2>&1 &
sanitizer_build=$!
trap 'kill -- -"$sanitizer_build" 2>/dev/null || kill "$sanitizer_build" 2>/dev/null || true' EXIT

formatting() {
  find core db server tests -name '*.cpp' -o -name '*.hpp' | sort |
    xargs clang-format --dry-run --Werror
}
phase "formatting (.clang-format)" formatting

# Debian's libbenchmark warns it was built as DEBUG, ours is not. Each runs for its shortest
# stable time: the suite checks that they run and print their comparisons; the README's
# numbers come from longer runs on a quiet machine.
benchmarks() {
  local bench
  for bench in build/release/bench/bench_*; do
    # bench_lab on a fifth of a lab (2*10^4 samples, 2*10^3 runs: 2 s to make, not 11) and three
    # page loads in the browser, not seven: the README's numbers are the full size's.
    HEM_BENCH_WRK_SECONDS=1 HEM_BENCH_LAB_SAMPLES=20000 HEM_BENCH_LAB_RUNS=2000 \
      HEM_BENCH_BROWSER_LOADS=3 "$bench" --benchmark_min_time=0.05
  done
}
phase "benchmarks (release build)" benchmarks
phase "Table 3 in the time domain end to end vs the NumPy peer (tests/bench/table3_vs_numpy.sh)" \
  tests/bench/table3_vs_numpy.sh build/release/hem

total=0
run_tests() {  # preset
  local log count
  log=$(mktemp)
  ctest --preset "$1" -j "$(nproc)" | tee "$log"
  count=$(sed -n 's/.*tests passed, 0 tests failed out of \([0-9]*\).*/\1/p' "$log")
  rm -f "$log"
  total=$((total + ${count:-0}))
}
phase "tests (release)" run_tests release

echo "== waiting for the sanitizer build"
if ! wait "$sanitizer_build"; then
  grep -E -B2 -A20 'error|FAILED' build/asan-build.log | head -200 || tail -100 build/asan-build.log
  echo "the sanitizer build failed; its log: build/asan-build.log"
  exit 1
fi
tail -1 build/asan-build.log
phase "tests (asan)" run_tests asan

echo "hem: $total passed, 0 failed"

#!/usr/bin/env bash
# Sets up, builds the release and the AddressSanitizer + UBSan presets, checks formatting, runs
# the benchmarks briefly (each printed with its baseline; the Table 3 sweep beside its NumPy
# peer), every test in both builds, and then
# each libFuzzer target for 10 s (scripts/fuzz.sh; a finding fails the script).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh --tests
cmake --preset asan >/dev/null
cmake --build --preset asan

echo "== formatting (.clang-format)"
find core db server tests -name '*.cpp' -o -name '*.hpp' | sort |
  xargs clang-format --dry-run --Werror

echo "== benchmarks (release build; Debian's libbenchmark warns it was built as DEBUG, ours is not)"
for bench in build/release/bench/bench_*; do
  "$bench" --benchmark_min_time=0.2
done
echo "== Table 3 in the time domain end to end vs the NumPy peer (tests/bench/table3_vs_numpy.sh)"
tests/bench/table3_vs_numpy.sh build/release/hem

total=0
for preset in release asan; do
  echo "== tests ($preset)"
  log=$(mktemp)
  ctest --preset "$preset" -j "$(nproc)" | tee "$log"
  count=$(sed -n 's/.*tests passed, 0 tests failed out of \([0-9]*\).*/\1/p' "$log")
  rm -f "$log"
  total=$((total + ${count:-0}))
done

# After the tests, so that a finding does not hide their results; builds the preset fuzz first.
scripts/fuzz.sh 10
echo "hem: $total passed, 0 failed"

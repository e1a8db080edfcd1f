#!/usr/bin/env bash
# The paper's Table 3 sweep in the time domain end to end, as a user runs it: two
# `hem simulate --method time-domain` invocations (Cases 1 and 2) of sample 1, timed with the
# process start-up, beside the vectorised NumPy RK4 peer (numpy_peer_table3.py) in the same run.
# The peer's K* is checked against hem's (1e-6 relative) so that both compute the same numbers.
# Without NumPy for /usr/bin/python3 the peer is skipped with a message (scripts/setup.sh
# --tests installs python3-numpy).
#
#   tests/bench/table3_vs_numpy.sh [path/to/hem]     (default build/release/hem)
set -euo pipefail
cd "$(dirname "$0")/../.."
hem=${1:-build/release/hem}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$hem" presets sample1 >"$work/sample1.json"
calc() { awk "BEGIN { print $1 }"; }
# One end-to-end run of both cases; prints "wall cpu" in seconds (bash's time: real, user + sys).
hem_run() {
  local TIMEFORMAT='%R %U %S' timing
  timing=$({ time {
    "$hem" simulate --params "$work/sample1.json" --method time-domain \
      --amplitude-mm 0.4,0.6,0.8,1.0 --freq-hz 2:50:2 >"$work/case1.csv" 2>/dev/null
    "$hem" simulate --params "$work/sample1.json" --method time-domain \
      --amplitude-mm 0.05,0.1 --freq-hz 20:200:5 >"$work/case2.csv" 2>/dev/null
  }; } 2>&1)
  read -r wall user sys <<<"$timing"
  echo "$wall $(calc "$user + $sys")"
}
# The best of three runs, for hem and for the peer alike: the machine is shared.
best="" best_cpu=""
for _ in 1 2 3; do
  read -r wall cpu <<<"$(hem_run)"
  if [[ -z $best ]] || [[ $(calc "$wall < $best") == 1 ]]; then best=$wall best_cpu=$cpu; fi
done
printf 'hem: Table 3 (two hem simulate --method time-domain runs, 174 dwells) in %.3f s end to end, %.3f s CPU (best of 3, %s threads)\n' \
  "$best" "$best_cpu" "${HEM_THREADS:-$(nproc)}"

if ! /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  echo "numpy peer: skipped (no NumPy for /usr/bin/python3; scripts/setup.sh --tests installs python3-numpy)"
  exit 0
fi
peer_out=$(/usr/bin/python3 tests/bench/numpy_peer_table3.py --params "$work/sample1.json" \
  --check "$work/case1.csv" "$work/case2.csv" --tolerance 1e-6 --repeat 3)
echo "$peer_out" | grep -v '^peer_seconds='
peer=$(echo "$peer_out" | sed -n 's/^peer_seconds=//p')
printf 'Table 3 sweep end to end: hem %.3f s vs the NumPy peer %.3f s: %.1fx (wall time, same run)\n' \
  "$best" "$peer" "$(calc "$peer / $best")"

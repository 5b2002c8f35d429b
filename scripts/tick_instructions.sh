#!/usr/bin/env bash
# Instructions per `track_tick` of each pair named (default: every bundled pair), counted by
# valgrind's callgrind: the difference of two runs of examples/tick_loop.rs (1000 and 3000 ticks)
# over 2000, so the set-up cancels. Deterministic where wall time on a shared machine is not: use it
# to compare two versions of the code; use scripts/bench_table.sh for the times.
#
#   scripts/tick_instructions.sh [PAIR ...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
command -v valgrind > /dev/null || { echo "error: valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
cargo build --release --features all-pairs --example tick_loop
bin=${CARGO_TARGET_DIR:-$root/target}/release/examples/tick_loop
pairs=("$@")
[ ${#pairs[@]} -gt 0 ] || pairs=(ur5_pair dual_panda ur5_panda planar_pair)
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" "$2" 2>&1 \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
for pair in "${pairs[@]}"; do
  a=$(count "$pair" 1000)
  b=$(count "$pair" 3000)
  echo "$pair $(( (b - a) / 2000 )) instructions per track_tick"
done

#!/usr/bin/env bash
# Regenerates the README's performance table with one command: builds `coopdyn` (release, no
# target-cpu flags) with the bundled pairs and the Pinocchio baseline
# (../shared/anchors/pinocchio-baseline, first build takes minutes), runs the baseline and
# `coopdyn bench --table` back to back (same sitting: compare ratios, not absolute times), and
# replaces the block between the `bench-table` markers of README.md.
#
#   scripts/bench_table.sh                     # rewrite README.md
#   scripts/bench_table.sh --print             # print the table only
#   scripts/bench_table.sh --native [--print]  # the second table: both sides for this CPU
#
# `--native` builds coopdyn with RUSTFLAGS="-C target-cpu=native" (in $CARGO_TARGET_DIR/native)
# and the Pinocchio programs with -march=native (pin_tick from the anchor's source; Pinocchio's
# algorithms are header templates compiled into them, its prebuilt libraries are not rebuilt), and
# rewrites the block between the `bench-table-native` markers instead.
#
# Environment: FEATURES (cargo features, default all-pairs), PIN_TICK (baseline binary, default
# /tmp/pin_tick; built when missing), PIN_KERNELS (scripts/pin_kernels.cpp's binary, default
# /tmp/pin_kernels), PIN_MOVING (scripts/pin_moving_base.cpp's binary, the free-floating tick
# baseline, default /tmp/pin_moving_base; built when missing or older than its source),
# COOPDYN_MOVING_PART (the `coopdyn bench --pair` part holding coopdyn's free-floating tick, see
# below), PIN_BASELINE_DIR (the anchor folder), PIN_VENV, CARGO_TARGET_DIR, BENCH_ITERATIONS
# (ticks for the latency percentiles, default 200000).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
native=
if [ "${1:-}" = "--native" ]; then
  native=1
  shift
fi
features=${FEATURES:-all-pairs}
suffix=${native:+_native}
pin=${PIN_TICK:-/tmp/pin_tick}$suffix
anchor=${PIN_BASELINE_DIR:-$root/../shared/anchors/pinocchio-baseline}
iterations=${BENCH_ITERATIONS:-200000}
target=${CARGO_TARGET_DIR:-$root/target}
cxxflags=()
build_line=()
if [ -n "$native" ]; then
  target=$target/native
  export RUSTFLAGS="-C target-cpu=native"
  # Known problem: against the prebuilt Pinocchio wheel (built for the default target) these
  # programs crash in `~ModelTpl` (the model's layout differs; -DEIGEN_MAX_ALIGN_BYTES=16 and
  # -DEIGEN_DONT_VECTORIZE did not help): the native table then has no Pinocchio columns (a
  # warning says so) until Pinocchio itself is built for the target.
  cxxflags=(-march=native)
  build_line=(--build '`RUSTFLAGS="-C target-cpu=native" cargo build --release`; coopdyn and, where its programs run, the Pinocchio baseline (C++ -O3 -march=native, `pin_tick`)')
fi

CARGO_TARGET_DIR=$target cargo build --release --features "$features" --bin coopdyn
bin=$target/release/coopdyn
if [ -z "$native" ] && [ ! -x "$pin" ]; then
  "$anchor/build.sh" "$pin"   # also installs Pinocchio into its private venv
fi
if [ -n "$native" ] && [ ! -x "${PIN_VENV:-$HOME/.cache/coopdyn-pin-baseline}/bin/python" ]; then
  "$anchor/build.sh" "${PIN_TICK:-/tmp/pin_tick}"   # installs Pinocchio into its private venv
fi
# Per-arm kernels for every arm (any joint count): scripts/pin_kernels.cpp, same flags as the anchor.
venv=${PIN_VENV:-$HOME/.cache/coopdyn-pin-baseline}
P=$("$venv/bin/python" -c "import cmeel,os;print(os.path.realpath(os.path.join(os.path.dirname(cmeel.__file__),'..','cmeel.prefix')))")
# One of this repository's Pinocchio programs (scripts/*.cpp) with the anchor's flags.
pin_build() { # SOURCE OUT
  g++ -O3 ${cxxflags[@]+"${cxxflags[@]}"} -DNDEBUG -std=c++17 \
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
    -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 \
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 \
    -I"$P/include" -I"$P/include/eigen3" -I"$P/include/urdfdom_headers" -I"$P/include/urdfdom" \
    "$1" -o "$2" -L"$P/lib" -lpinocchio_default -lpinocchio_parsers -Wl,-rpath,"$P/lib"
}
if [ -n "$native" ] && { [ ! -x "$pin" ] || [ "$anchor/pin_tick.cpp" -nt "$pin" ]; }; then
  pin_build "$anchor/pin_tick.cpp" "$pin"
fi
pink=${PIN_KERNELS:-/tmp/pin_kernels}$suffix
if [ ! -x "$pink" ] || [ scripts/pin_kernels.cpp -nt "$pink" ]; then
  pin_build scripts/pin_kernels.cpp "$pink"
fi
# The free-floating tick on a free-flyer tree (scripts/pin_moving_base.cpp). Optional: if it does
# not build, the table goes without its rows (a warning says so).
pinm=${PIN_MOVING:-/tmp/pin_moving_base}$suffix
if [ ! -x "$pinm" ] || [ scripts/pin_moving_base.cpp -nt "$pinm" ]; then
  pin_build scripts/pin_moving_base.cpp "$pinm" ||
    echo "warning: scripts/pin_moving_base.cpp did not build; no moving-base rows" >&2
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A baseline program run three times, its `<name> <value> ns` lines the best of the three (other
# lines from the first run): the shared machine's speed drifts over seconds (one ur5_pair
# inverse-dynamics tick read 5.7, 5.7 and 7.5 µs in three consecutive runs), and coopdyn's side
# is a best of interleaved rounds as well.
best_of_3() { # CMD ARGS... (output on stdout; fails when the first run fails)
  "$@" > "$tmp/run1" || return 1
  "$@" > "$tmp/run2" || cp "$tmp/run1" "$tmp/run2"
  "$@" > "$tmp/run3" || cp "$tmp/run1" "$tmp/run3"
  awk 'FNR == 1 { f++ }
    { line[f, FNR] = $0; n[f] = FNR }
    NF >= 3 && $NF == "ns" { k = $0; sub(/[ \t]+[^ \t]+[ \t]+ns[ \t]*$/, "", k)
      if (!(k in best) || $(NF - 1) + 0 < best[k] + 0) best[k] = $(NF - 1) }
    END { for (i = 1; i <= n[1]; i++) { l = line[1, i]; split(l, w)
      if (w[length(w)] == "ns") { k = l; sub(/[ \t]+[^ \t]+[ \t]+ns[ \t]*$/, "", k)
        sub(/[^ \t]+[ \t]+ns[ \t]*$/, best[k] " ns", l) }
      print l } }' "$tmp/run1" "$tmp/run2" "$tmp/run3"
}
# The baseline models two identical 6-joint arms (bases at x = -/+0.5, yaw pi; r = 0.25 m along the
# tool z; 2 kg object; weighted 1/2, 1/2): exactly robots/ur5_pair. Other pairs get no Pinocchio
# tick column (pin_tick refuses arms that are not 6-joint); every arm gets the per-arm kernels.
pins=()
pairs=$("$bin" pairs | cut -f1)
if grep -qx ur5_pair <<< "$pairs"; then
  if best_of_3 "$pin" robots/ur5_pair/ur5.urdf tool0 > "$tmp/ur5_pair.txt"; then
    pins+=(--pinocchio "ur5_pair=$tmp/ur5_pair.txt")
  else
    echo "warning: $pin failed; the table goes without the Pinocchio tick" >&2
  fi
fi
for pair in $pairs; do
  toml=robots/$pair/pair.toml
  [ -f "$toml" ] || continue
  urdfs=($(sed -n 's/^urdf *= *"\(.*\)".*/\1/p' "$toml"))
  tips=($(sed -n 's/^tip_link *= *"\(.*\)".*/\1/p' "$toml"))
  for k in $(seq 0 $((${#urdfs[@]} - 1))); do
    [ -n "${urdfs[$k]:-}" ] && [ -n "${tips[$k]:-}" ] || continue
    if best_of_3 "$pink" "robots/$pair/${urdfs[$k]}" "${tips[$k]}" > "$tmp/$pair.arm$((k + 1)).txt"; then
      pins+=(--pinocchio "$pair.arm$((k + 1))=$tmp/$pair.arm$((k + 1)).txt")
    fi
  done
done
# Moving bases (issue 13): the Pinocchio free-floating tick for every compiled-in pair with a
# free_floating [base] and two 6-joint arms (pin_moving_base refuses others: planar swain_morris).
moving=()
if [ -x "$pinm" ]; then
  for pair in $pairs; do
    toml=robots/$pair/pair.toml
    [ -f "$toml" ] && grep -q '^kind *= *"free_floating"' "$toml" || continue
    if best_of_3 "$pinm" "$toml" > "$tmp/$pair.moving.txt" 2> "$tmp/$pair.moving.err"; then
      moving+=("$pair")
    elif ! grep -q "not covered:" "$tmp/$pair.moving.err"; then
      echo "warning: pin_moving_base on $pair failed:" >&2
      cat "$tmp/$pair.moving.txt" "$tmp/$pair.moving.err" >&2
    fi
  done
fi
date=$(date -u +"%Y-%m-%d %H:%M UTC")
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
machine="${cpu:-unknown CPU}, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$bin" bench --table --iterations "$iterations" "${pins[@]}" --date "$date" --machine "$machine" \
  ${build_line[@]+"${build_line[@]}"} > "$tmp/table.md"

# The moving-base rows (after coopdyn's table, same sitting).
ns_of() { # FILE NAME: the value of a `<NAME> <value> ns` line
  awk -v n="$2" 'NF >= 3 && $NF == "ns" { line = $0; sub(/[ \t]+[^ \t]+[ \t]+ns[ \t]*$/, "", line)
    if (line == n) { print $(NF - 1); exit } }' "$1"
}
# coopdyn's free-floating tick (MovingChain::track_tick with a free-floating base, the counterpart
# of Pinocchio's free-floating tick) is the `coopdyn bench --pair PAIR` part line
# `moving.track_tick.free_floating <value> ns` (mean of a batch, best of 15, as the table's rows;
# the table itself has the moving-base rows of every kind and their ratio to ur5_pair's tick).
moving_part=${COOPDYN_MOVING_PART:-moving.track_tick.free_floating}
for pair in ${moving[@]+"${moving[@]}"}; do
  f=$tmp/$pair.moving.txt
  pin_ns=$(ns_of "$f" "free-floating tick (inverse-dynamics form)")
  coopdyn_ns=""
  if "$bin" bench --pair "$pair" --iterations 1000 > "$tmp/$pair.bench.txt" 2> /dev/null; then
    coopdyn_ns=$(ns_of "$tmp/$pair.bench.txt" "$moving_part")
  fi
  {
    echo
    echo "#### $pair, free-floating base (Pinocchio: free-flyer root joint with both arms appended, \`scripts/pin_moving_base.cpp\`)"
    echo
    echo "| kernel | ops | ns | Pinocchio ns | ratio |"
    echo "|---|---:|---:|---:|---:|"
    for k in "crba (floating tree, WORLD)" "nle (floating tree)" \
             "fk(q, v, 0) + tip J + classical acc x2" "free-floating tick via computeAllTerms"; do
      echo "| Pinocchio $k | – |  | $(printf '%.0f' "$(ns_of "$f" "$k")") |  |"
    done
    if [ -n "$coopdyn_ns" ]; then
      ratio=$(awk -v p="$pin_ns" -v c="$coopdyn_ns" 'BEGIN { r = p / c;
        printf "%.2f× (%s ≥ 5×)", r, (r >= 5 ? "meets" : "misses") }')
      echo "| **free-floating tick ($moving_part)** vs inverse-dynamics form | – | **$coopdyn_ns** | $(printf '%.0f' "$pin_ns") | $ratio |"
    else
      echo "| **free-floating tick** vs inverse-dynamics form | – | not yet timed (no \`$moving_part\` part in \`coopdyn bench --pair $pair\`) | $(printf '%.0f' "$pin_ns") | target ≥ 5× |"
    fi
  } >> "$tmp/table.md"
done

if [ "${1:-}" = "--print" ]; then
  cat "$tmp/table.md"
  exit 0
fi
begin='<!-- bench-table:begin (scripts/bench_table.sh) -->'
end='<!-- bench-table:end -->'
if [ -n "$native" ]; then
  begin='<!-- bench-table-native:begin (scripts/bench_table.sh --native) -->'
  end='<!-- bench-table-native:end -->'
fi
if ! grep -qF "$begin" README.md; then
  echo "README.md has no '$begin' marker" >&2
  exit 1
fi
awk -v b="$begin" -v e="$end" -v f="$tmp/table.md" '
  $0 == b { print; while ((getline line < f) > 0) print line; skip = 1; next }
  $0 == e { skip = 0 }
  !skip { print }
' README.md > "$tmp/README.md"
cp "$tmp/README.md" README.md
echo "README.md: performance table updated"

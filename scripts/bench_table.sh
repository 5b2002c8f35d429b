#!/usr/bin/env bash
# Regenerates the README's performance table with one command: builds `coopdyn` (release, no
# target-cpu flags) with the bundled pairs and the Pinocchio baseline
# (../shared/anchors/pinocchio-baseline, first build takes minutes), runs the baseline and
# `coopdyn bench --table` back to back (same sitting: compare ratios, not absolute times), and
# replaces the block between the `bench-table` markers of README.md.
#
#   scripts/bench_table.sh            # rewrite README.md
#   scripts/bench_table.sh --print    # print the table only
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
features=${FEATURES:-all-pairs}
pin=${PIN_TICK:-/tmp/pin_tick}
anchor=${PIN_BASELINE_DIR:-$root/../shared/anchors/pinocchio-baseline}
iterations=${BENCH_ITERATIONS:-200000}
target=${CARGO_TARGET_DIR:-$root/target}

cargo build --release --features "$features" --bin coopdyn
bin=$target/release/coopdyn
if [ ! -x "$pin" ]; then
  "$anchor/build.sh" "$pin"   # also installs Pinocchio into its private venv
fi
# Per-arm kernels for every arm (any joint count): scripts/pin_kernels.cpp, same flags as the anchor.
venv=${PIN_VENV:-$HOME/.cache/coopdyn-pin-baseline}
P=$("$venv/bin/python" -c "import cmeel,os;print(os.path.realpath(os.path.join(os.path.dirname(cmeel.__file__),'..','cmeel.prefix')))")
# One of this repository's Pinocchio programs (scripts/*.cpp) with the anchor's flags.
pin_build() { # SOURCE OUT
  g++ -O3 -DNDEBUG -std=c++17 \
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
    -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 \
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 \
    -I"$P/include" -I"$P/include/eigen3" -I"$P/include/urdfdom_headers" -I"$P/include/urdfdom" \
    "$1" -o "$2" -L"$P/lib" -lpinocchio_default -lpinocchio_parsers -Wl,-rpath,"$P/lib"
}
pink=${PIN_KERNELS:-/tmp/pin_kernels}
if [ ! -x "$pink" ] || [ scripts/pin_kernels.cpp -nt "$pink" ]; then
  pin_build scripts/pin_kernels.cpp "$pink"
fi
# The free-floating tick on a free-flyer tree (scripts/pin_moving_base.cpp). Optional: if it does
# not build, the table goes without its rows (a warning says so).
pinm=${PIN_MOVING:-/tmp/pin_moving_base}
if [ ! -x "$pinm" ] || [ scripts/pin_moving_base.cpp -nt "$pinm" ]; then
  pin_build scripts/pin_moving_base.cpp "$pinm" ||
    echo "warning: scripts/pin_moving_base.cpp did not build; no moving-base rows" >&2
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The baseline models two identical 6-joint arms (bases at x = -/+0.5, yaw pi; r = 0.25 m along the
# tool z; 2 kg object; weighted 1/2, 1/2): exactly robots/ur5_pair. Other pairs get no Pinocchio
# tick column (pin_tick refuses arms that are not 6-joint); every arm gets the per-arm kernels.
pins=()
pairs=$("$bin" pairs | cut -f1)
if grep -qx ur5_pair <<< "$pairs"; then
  "$pin" robots/ur5_pair/ur5.urdf tool0 > "$tmp/ur5_pair.txt"
  pins+=(--pinocchio "ur5_pair=$tmp/ur5_pair.txt")
fi
for pair in $pairs; do
  toml=robots/$pair/pair.toml
  [ -f "$toml" ] || continue
  urdfs=($(sed -n 's/^urdf *= *"\(.*\)".*/\1/p' "$toml"))
  tips=($(sed -n 's/^tip_link *= *"\(.*\)".*/\1/p' "$toml"))
  for k in $(seq 0 $((${#urdfs[@]} - 1))); do
    [ -n "${urdfs[$k]:-}" ] && [ -n "${tips[$k]:-}" ] || continue
    if "$pink" "robots/$pair/${urdfs[$k]}" "${tips[$k]}" > "$tmp/$pair.arm$((k + 1)).txt"; then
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
    if "$pinm" "$toml" > "$tmp/$pair.moving.txt" 2> "$tmp/$pair.moving.err"; then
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
  > "$tmp/table.md"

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

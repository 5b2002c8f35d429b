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
# /tmp/pin_kernels), PIN_BASELINE_DIR (the anchor folder), PIN_VENV, CARGO_TARGET_DIR,
# BENCH_ITERATIONS (ticks for the latency percentiles, default 200000).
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
pink=${PIN_KERNELS:-/tmp/pin_kernels}
if [ ! -x "$pink" ] || [ scripts/pin_kernels.cpp -nt "$pink" ]; then
  venv=${PIN_VENV:-$HOME/.cache/coopdyn-pin-baseline}
  P=$("$venv/bin/python" -c "import cmeel,os;print(os.path.realpath(os.path.join(os.path.dirname(cmeel.__file__),'..','cmeel.prefix')))")
  g++ -O3 -DNDEBUG -std=c++17 \
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
    -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 \
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 \
    -I"$P/include" -I"$P/include/eigen3" -I"$P/include/urdfdom_headers" -I"$P/include/urdfdom" \
    scripts/pin_kernels.cpp -o "$pink" -L"$P/lib" -lpinocchio_default -lpinocchio_parsers -Wl,-rpath,"$P/lib"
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
date=$(date -u +"%Y-%m-%d %H:%M UTC")
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
machine="${cpu:-unknown CPU}, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$bin" bench --table --iterations "$iterations" "${pins[@]}" --date "$date" --machine "$machine" \
  > "$tmp/table.md"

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

#!/usr/bin/env bash
# The firmware claim on a firmware target: builds firmware/ (coopdyn-generated's ur5_pair without
# `std`, and the runtime) for thumbv7em-none-eabihf (Cortex-M4F/M7), runs its loop — a full
# track_tick per period, status checked, then the plant — under QEMU (mps2-an386, semihosting),
# runs the same scenario on the host (examples/firmware_reference.rs) and compares the printed
# torques bit for bit; exits non-zero if one differs (or either side stopped early). Also prints
# the firmware's flash size and its measured stack high-water mark (scripts/firmware_qemu.py).
#
#   scripts/firmware_qemu.sh [--ticks N] [--probes]
#
#   --ticks N   control periods on both sides (default 500; COOPDYN_FIRMWARE_TICKS at build time)
#   --probes    also build the size/stack probes (firmware/examples/tick.rs, no_tick.rs): the
#               flash the tick adds to a firmware and the tick's own stack use
#
# Installs nothing. Needs qemu-system-arm, python3, nm/size (binutils or llvm-nm/llvm-size) and
# one of two toolchains for the target (README, "Firmware (Cortex-M)"):
#   - rustup: `rustup target add thumbv7em-none-eabihf` (cargo from PATH);
#   - Debian 12: `apt-get install rustc-web cargo-web rust-web-src lld qemu-system-arm`, whose
#     /usr/bin/cargo and /usr/bin/rustc build `core` for the target (-Zbuild-std, RUSTC_BOOTSTRAP=1)
#     and link with ld.lld.
# FIRMWARE_TOOLCHAIN=rustup|debian picks one (default: rustup's if it has the target, else
# Debian's). Firmware artefacts go to FIRMWARE_TARGET_DIR (default firmware/target); the host
# example to CARGO_TARGET_DIR (default target), built with FIRMWARE_HOST_CARGO_FLAGS (default
# none; CI passes `--workspace --features all-pairs` to reuse its test build).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

probes=0
while [ $# -gt 0 ]; do
  case "$1" in
    --ticks)
      [[ ${2:-} =~ ^[0-9]+$ ]] || { echo "error: --ticks takes a count" >&2; exit 2; }
      export COOPDYN_FIRMWARE_TICKS=$2
      shift 2
      ;;
    --probes) probes=1; shift ;;
    *) echo "usage: scripts/firmware_qemu.sh [--ticks N] [--probes]" >&2; exit 2 ;;
  esac
done

target=thumbv7em-none-eabihf
has_target() { # rustc with a prebuilt core for the target
  local dir
  dir=$("$1" --print target-libdir --target "$target" 2>/dev/null) || return 1
  compgen -G "$dir/libcore-*.rlib" >/dev/null
}
toolchain=${FIRMWARE_TOOLCHAIN:-}
if [ -z "$toolchain" ]; then
  if command -v rustc >/dev/null && has_target rustc; then
    toolchain=rustup
  elif [ -x /usr/bin/cargo ] && [ -d /usr/lib/rustlib/src/rust/library/core ]; then
    toolchain=debian
  else
    echo "error: no toolchain for $target: run \`rustup target add $target\`, or on Debian 12" \
      "\`apt-get install rustc-web cargo-web rust-web-src lld qemu-system-arm\`" >&2
    exit 1
  fi
fi
case "$toolchain" in
  rustup) fw_cargo=(cargo) build_std=() ;;
  debian)
    fw_cargo=(env RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1
      CARGO_TARGET_THUMBV7EM_NONE_EABIHF_LINKER=ld.lld /usr/bin/cargo)
    build_std=(-Zbuild-std=core -Zbuild-std-features=compiler-builtins-mem)
    ;;
  *) echo "error: FIRMWARE_TOOLCHAIN must be rustup or debian" >&2; exit 2 ;;
esac
for tool in qemu-system-arm python3; do
  command -v "$tool" >/dev/null || { echo "error: $tool not found" >&2; exit 1; }
done
nm=$(command -v llvm-nm || command -v nm) || { echo "error: nm not found" >&2; exit 1; }
size=$(command -v llvm-size || command -v size) || { echo "error: size not found" >&2; exit 1; }

fw_target=${FIRMWARE_TARGET_DIR:-$root/firmware/target}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

echo "== firmware ($toolchain toolchain: $("${fw_cargo[@]}" --version))"
examples=()
[ "$probes" = 1 ] && examples=(--example tick --example no_tick)
(cd firmware && CARGO_TARGET_DIR=$fw_target "${fw_cargo[@]}" build --release --locked \
  "${build_std[@]}" --bin coopdyn-firmware "${examples[@]}")
elf=$fw_target/$target/release/coopdyn-firmware

echo "== host (examples/firmware_reference.rs)"
# shellcheck disable=SC2086 # flags are words
cargo build --release ${FIRMWARE_HOST_CARGO_FLAGS:-} --example firmware_reference
"${CARGO_TARGET_DIR:-target}/release/examples/firmware_reference" > "$out/host.txt"

flash() { # text + data (what goes to flash) of an ELF
  "$size" -B "$1" | awk 'NR == 2 { print $1 + $2 }'
}

echo "== QEMU (mps2-an386, Cortex-M4)"
start=$(date +%s%N)
status=0
python3 scripts/firmware_qemu.py "$elf" "$out/fw.txt" --nm "$nm" > "$out/stack.txt" || status=$?
secs=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
cat "$out/stack.txt"
if [ "$status" != 0 ]; then
  echo "error: the firmware run failed (exit $status); its last lines:" >&2
  tail -n 3 "$out/fw.txt" >&2
  exit 1
fi
"$size" "$elf"

# Both sides print `tick STEP STATUS TAU1 … TAU12` (hex of the bits) and `done N ticks`.
awk -v secs="$secs" '
  FNR == NR { host[FNR] = $0; nh = FNR; next }
  { fw[FNR] = $0; nf = FNR }
  END {
    bad = 0; torques = 0
    for (i = 1; i <= (nh > nf ? nh : nf); i++) {
      if (!(i in host) || !(i in fw)) { bad++; if (bad <= 5) print "line " i ": missing on one side"; continue }
      split(host[i], h, " "); split(fw[i], f, " ")
      if (h[1] != "tick") { if (host[i] != fw[i]) { bad++; print "line " i ": host `" host[i] "`, firmware `" fw[i] "`" }; continue }
      if (h[2] != f[2] || h[3] != f[3]) { bad++; if (bad <= 5) print "tick " h[2] ": status " h[3] " (host) vs " f[3] " (firmware)" }
      for (k = 4; k <= 15; k++) {
        torques++
        if (h[k] != f[k]) { bad++; if (bad <= 5) print "tick " h[2] " torque " k - 3 ": host " h[k] ", firmware " f[k] }
      }
    }
    if (host[nh] !~ /^done / || fw[nf] !~ /^done /) { bad++; print "a side did not finish its ticks" }
    if (bad) { print bad " differences"; exit 1 }
    printf "compared %d torques (%d ticks): all bit-identical (QEMU run %s s)\n", torques, nh - 1, secs
  }' "$out/host.txt" "$out/fw.txt"
echo "firmware flash (text + data): $(flash "$elf") bytes"

if [ "$probes" = 1 ]; then
  echo "== probes (firmware/examples: tick.rs, no_tick.rs)"
  ex=$fw_target/$target/release/examples
  "$size" "$ex/tick" "$ex/no_tick"
  python3 scripts/firmware_qemu.py "$ex/tick" "$out/tick.txt" --nm "$nm" > "$out/tick_stack.txt" || {
    echo "error: the tick probe failed; its last lines:" >&2
    tail -n 3 "$out/tick.txt" >&2
    exit 1
  }
  tail -n 1 "$out/tick.txt"
  echo "tick probe $(cat "$out/tick_stack.txt")"
  echo "track_tick adds $(($(flash "$ex/tick") - $(flash "$ex/no_tick"))) bytes of flash" \
    "(tick probe $(flash "$ex/tick") - no_tick probe $(flash "$ex/no_tick"))"
fi

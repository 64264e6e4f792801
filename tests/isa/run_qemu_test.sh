#!/usr/bin/env bash
# One tessera-render binary for every x86-64 CPU: run as built on this machine, then under qemu
# as a CPU without AVX (Nehalem: SSE4.2) and one without SSE4.1 (qemu64), it must pick the sse4
# and scalar kernels (its --stats say which) and draw the same picture, byte for byte. Any
# instruction of a wider ISA outside the kernels the binary picked would stop it with SIGILL.
set -u
render=$1 scratch=$2
fail() {
  echo "isa test: $*" >&2
  exit 1
}
command -v qemu-x86_64 >/dev/null || fail "qemu-x86_64 is missing (Debian package qemu-user)"
rm -rf "$scratch" && mkdir -p "$scratch" || fail "cannot make $scratch"
args=(--size 128x96 --shadow-map 256 --threads 2)

"$render" "${args[@]}" --out "$scratch/native.png" --stats "$scratch/native.json" ||
  fail "the native run failed"
for run in Nehalem:sse4 qemu64:scalar; do
  cpu=${run%%:*} isa=${run##*:}
  qemu-x86_64 -cpu "$cpu" "$render" "${args[@]}" --out "$scratch/$cpu.png" \
    --stats "$scratch/$cpu.json"
  rc=$?
  [ $rc -eq 0 ] || fail "under qemu -cpu $cpu: exit status $rc"
  grep -q "\"isa\": *\"$isa\"" "$scratch/$cpu.json" ||
    fail "under qemu -cpu $cpu: expected the $isa kernels; stats: $(cat "$scratch/$cpu.json")"
  cmp -s "$scratch/native.png" "$scratch/$cpu.png" ||
    fail "under qemu -cpu $cpu the picture differs from the native one ($scratch)"
  echo "qemu -cpu $cpu: $isa kernels, the same picture"
done

#!/usr/bin/env bash
# Runs the probe under qemu with a CPU model that lacks the build's ISA and expects the start-up
# check's message and exit status 1 (not SIGILL, not a normal run).
set -u
probe=$1 cpu_model=$2 isa_name=$3
if ! command -v qemu-x86_64 >/dev/null; then
    echo "qemu-x86_64 is missing (Debian package qemu-user)" >&2
    exit 1
fi
out=$(qemu-x86_64 -cpu "$cpu_model" "$probe" 2>&1)
rc=$?
echo "$out"
[ $rc -eq 1 ] || { echo "expected exit status 1, got $rc" >&2; exit 1; }
echo "$out" | grep -q "built for $isa_name, which this CPU does not support" || {
    echo "expected the start-up check's message" >&2; exit 1; }
# And on this machine, which has the ISA, the probe runs normally.
"$probe" | grep -q "probe ran" || { echo "probe failed to run natively" >&2; exit 1; }

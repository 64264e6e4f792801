#!/usr/bin/env bash
# Builds the whole test suite with AddressSanitizer + UndefinedBehaviorSanitizer (clang) and runs
# it; any report fails the run. Not the `slow` label's whole-program checks (installing into a
# consumer project, qemu), which the plain suite runs: they check packaging and instruction sets,
# not memory. Installs what it needs. Extra arguments go to ctest (e.g. -R Pipeline).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/asan_build.sh
ensure_packages "${asan_packages[@]}" assimp-testmodels libsdl2-dev xvfb xauth

configure_asan_build
cmake --build "$asan_build" -j"$(jobs)"
ctest --test-dir "$asan_build" --output-on-failure -j"$(jobs)" -LE '^slow$' "$@"

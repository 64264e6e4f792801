#!/usr/bin/env bash
# The README's test command, and CI's: builds and runs the whole test suite, then the same suite
# under AddressSanitizer + UBSan and under ThreadSanitizer, then every fuzz target for a bounded
# time. Installs what it needs.
# Usage: scripts/test.sh [suite|asan|tsan|fuzz]...   (default: all four, in that order)
#   TESSERA_FUZZ_SECONDS   seconds per fuzz target (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/asan_build.sh

phases=("$@")
[ ${#phases[@]} -eq 0 ] && phases=(suite asan tsan fuzz)

# Everything at once, so a machine without root sees one apt-get line for all phases.
ensure_packages cmake make g++ libgtest-dev libstb-dev libtinygltf-dev libtinyobjloader-dev \
    assimp-testmodels qemu-user libsdl2-dev xvfb xauth "${asan_packages[@]}"

suite() {
    local build=build/test
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTESSERA_WERROR=ON >/dev/null
    cmake --build "$build" -j"$(jobs)"
    ctest --test-dir "$build" --output-on-failure -j"$(jobs)"
}

summary=()
for phase in "${phases[@]}"; do
    start=$SECONDS
    echo "== $phase" >&2
    case "$phase" in
        suite) suite ;;
        asan) bash scripts/asan.sh ;;
        tsan) bash scripts/tsan.sh ;;
        fuzz) bash scripts/fuzz.sh "${TESSERA_FUZZ_SECONDS:-60}" ;;
        *) echo "unknown phase '$phase' (suite, asan, tsan or fuzz)" >&2; exit 2 ;;
    esac
    summary+=("$phase $((SECONDS - start)) s")
done
echo "== passed: ${summary[*]}" >&2

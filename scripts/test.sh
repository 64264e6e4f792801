#!/usr/bin/env bash
# The README's test command, and CI's: builds and runs the whole test suite (which replays every
# fuzz target's committed corpus and regressions), the same suite under AddressSanitizer + UBSan
# and under ThreadSanitizer, the decoders' inputs under valgrind memcheck, then a short fuzz
# run with a fixed seed and a fixed number of executions. Nothing in it depends on a random
# seed or on the machine's speed: the same commit always gets the same verdict. Open-ended
# fuzzing is scripts/fuzz.sh, by hand. Installs what it needs.
# Usage: scripts/test.sh [suite|asan|tsan|memcheck|fuzz]...   (default: all five, in that order)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/asan_build.sh

phases=("$@")
[ ${#phases[@]} -eq 0 ] && phases=(suite asan tsan memcheck fuzz)

# Everything at once, so a machine without root sees one apt-get line for all phases.
ensure_packages cmake make g++ libgtest-dev libspng-dev libjpeg62-turbo-dev libturbojpeg0-dev libtinygltf-dev libtinyobjloader-dev \
    assimp-testmodels qemu-user libsdl2-dev xvfb xauth valgrind "${asan_packages[@]}"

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
        memcheck) bash scripts/memcheck.sh ;;
        # fuzz_pipeline draws on several threads, whose timing steers libFuzzer's coverage: it
        # is replayed by the suite, and fuzzed open-endedly by hand only.
        fuzz) bash scripts/fuzz.sh --seed 1 --runs 4000 fuzz_image fuzz_obj fuzz_gltf ;;
        *) echo "unknown phase '$phase' (suite, asan, tsan, memcheck or fuzz)" >&2; exit 2 ;;
    esac
    summary+=("$phase $((SECONDS - start)) s")
done
echo "== passed: ${summary[*]}" >&2

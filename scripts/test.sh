#!/usr/bin/env bash
# The README's test command, and CI's: builds and runs the whole test suite (which replays every
# fuzz target's committed corpus and regressions, with seeded variants of each), the same suite
# under AddressSanitizer + UBSan, the tests that start threads under ThreadSanitizer, and the
# decoders' inputs under valgrind memcheck. Nothing in it depends on a random seed, on coverage
# feedback or on the machine's speed: the same commit always gets the same verdict. Open-ended
# fuzzing is scripts/fuzz.sh, by hand. Installs what it needs.
# Usage: scripts/test.sh [suite|asan|tsan|memcheck|unit|property|cli]...
#   default: suite asan tsan memcheck, in that order (CI's command)
#   unit, property, cli: the plain build's tests of that CTest label only, the loop to use while
#   developing (unit runs in well under a minute once built; see tests/CMakeLists.txt)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/asan_build.sh

phases=("$@")
[ ${#phases[@]} -eq 0 ] && phases=(suite asan tsan memcheck)

# Everything at once, so a machine without root sees one apt-get line for all phases.
ensure_packages cmake make g++ libgtest-dev libspng-dev libjpeg62-turbo-dev libturbojpeg0-dev libtinygltf-dev nlohmann-json3-dev libtinyobjloader-dev \
    assimp-testmodels qemu-user libsdl2-dev xvfb xauth valgrind "${asan_packages[@]}"

# The plain build, optimised as released. Line tables only (-g1): backtraces and perf still name
# file and line, and the build takes a quarter less time than with full debug information.
build=build/test
configure_and_build() {
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DTESSERA_WERROR=ON >/dev/null
    cmake --build "$build" -j"$(jobs)"
}

suite() {
    configure_and_build
    ctest --test-dir "$build" --output-on-failure -j"$(jobs)"
}

# One label of the plain build's tests.
labelled() {
    configure_and_build
    ctest --test-dir "$build" --output-on-failure -j"$(jobs)" -L "^$1\$"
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
        unit | property | cli) labelled "$phase" ;;
        *) echo "unknown phase '$phase' (suite, asan, tsan, memcheck, unit, property or cli)" >&2; exit 2 ;;
    esac
    summary+=("$phase $((SECONDS - start)) s")
done
echo "== passed: ${summary[*]}" >&2

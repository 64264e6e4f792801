#!/usr/bin/env bash
# Builds the tests that start threads with ThreadSanitizer and runs them; the first data race or
# lock-order inversion reported fails the run. Left out, as they start no thread (the plain and
# ASan runs have them): the test folders of the SIMD lanes, math, images, textures, clipping,
# setup, binning, the depth test and the reference pipeline; the fuzz inputs of the decoders and
# of the deflate encoder; installing; the tools' large-page operator new (compiled out under
# ThreadSanitizer, which brings its own: its tests would time the sanitizer's allocator).
# Installs what it needs. Extra arguments go to ctest (e.g. -R Pipeline).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
ensure_packages cmake make g++ libgtest-dev libspng-dev libjpeg62-turbo-dev libturbojpeg0-dev libtinygltf-dev nlohmann-json3-dev libtinyobjloader-dev \
    assimp-testmodels libsdl2-dev xvfb xauth

build=build/tsan
# -O1: a shorter build than RelWithDebInfo, runs short enough for CI, reports still readable.
# The tools' and tests' declared shaders for one instruction set, scalar (every other entry runs
# it, cmake/TesseraShaders.cmake): what ThreadSanitizer checks is how the workers share data,
# which does not depend on the lanes; the tests' own shaders still run on this machine's.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1 -fsanitize=thread" \
    -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DTESSERA_WERROR=ON \
    -DTESSERA_SHADER_ISAS=scalar \
    -DTESSERA_SKIP_TEST_MODULES="simd;math;image;texture;geometry;bin;fragment;reference" \
    >/dev/null
cmake --build "$build" -j"$(jobs)"
# second_deadlock_stack: a lock-order report then shows both acquisitions, not just one.
# scripts/tsan.supp: the system GL driver tessera-view's window loads, not Tessera.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp \
${TSAN_OPTIONS:-}"
ctest --test-dir "$build" --output-on-failure -j"$(jobs)" -LE '^slow$' \
    -E '^(ImageFuzzRegressions|PngFuzzRegressions|JpegFuzzRegressions|LargePageNew)\.|^fuzz_replay\.fuzz_(image|gltf|obj|deflate)$' \
    "$@"

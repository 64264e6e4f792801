#!/usr/bin/env bash
# The image and scene fuzz targets' committed inputs (fuzz/corpus/ and fuzz/regressions/) and
# the image library's tests under valgrind memcheck: any use of an uninitialised value, or any
# invalid read or write, fails. This is how a decoder handing back pixels it never wrote is
# caught (the fuzz_image CI failure of issue 20); MSan cannot be used here, since Debian's
# libspng, libjpeg-turbo and zlib are not built with it.
# valgrind 3.19 cannot run AVX-512 code, so this build is scalar (build/memcheck), and the
# kernels the library picks at run time are capped at AVX2 (TESSERA_ISA). The tools' shaders are
# compiled for scalar only (TESSERA_SHADER_ISAS; every other entry runs those): what this checks
# is the decoders' and loaders' memory, not the shaders' lanes, which the ASan build checks.
# Images come from operator new here, not from their own mappings (TESSERA_LARGE_PAGES=OFF),
# so that memcheck knows where each one ends.
# Usage: scripts/memcheck.sh [ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
ensure_packages cmake make g++ valgrind libgtest-dev libspng-dev libjpeg62-turbo-dev \
    libturbojpeg0-dev libtinygltf-dev nlohmann-json3-dev libtinyobjloader-dev

build=build/memcheck
# Line tables only (-g1), as in the plain suite: valgrind's reports still name file and line.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DTESSERA_SIMD=scalar \
    -DTESSERA_MEMCHECK=ON -DTESSERA_WERROR=ON -DTESSERA_SHADER_ISAS=scalar \
    -DTESSERA_LARGE_PAGES=OFF >/dev/null
cmake --build "$build" -j"$(jobs)" --target replay_fuzz_image replay_fuzz_deflate replay_fuzz_gltf \
    replay_fuzz_obj test_io
TESSERA_ISA=avx2 ctest --test-dir "$build" -L memcheck --output-on-failure -j"$(jobs)" "$@"

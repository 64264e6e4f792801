# The AddressSanitizer + UndefinedBehaviorSanitizer build, shared by scripts/asan.sh (the test
# suite) and scripts/fuzz.sh (the libFuzzer targets): one configuration, built once in CI.
# clang, because libFuzzer is clang's; every library also carries libFuzzer's coverage
# instrumentation (fuzzer-no-link) so the fuzz targets can link against the same objects.
# -O1 keeps the build and the runs short and the reports readable.
# Usage: configure_asan_build (sourced by the scripts in scripts/, after lib/packages.sh)

asan_build=build/asan
asan_packages=(cmake make clang-14 libclang-rt-14-dev libgtest-dev libspng-dev libjpeg62-turbo-dev libturbojpeg0-dev libtinygltf-dev nlohmann-json3-dev
    libtinyobjloader-dev)

# The shader kernels of tessera_add_shaders (the tools' and the tests' SceneShader) at width 1
# only (cmake/TesseraShaders.cmake), as in the TSan build: the same lane code runs here in each
# test file's own shaders, compiled for the machine's lanes (TESSERA_SIMD), while the kernels
# for a second ISA were 200 s of this build's 1,200 s of compiling. The library's own kernels
# (rasterizer, binning) keep every width.
shader_isas=(-DTESSERA_SHADER_ISAS=scalar)

configure_asan_build() {
    local flags="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=address,undefined"
    flags+=" -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link"
    CC=clang-14 CXX=clang++-14 cmake -S . -B "$asan_build" -DCMAKE_BUILD_TYPE=None \
        -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
        -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
        -DTESSERA_WERROR=ON -DTESSERA_BUILD_FUZZERS=ON "${shader_isas[@]}" "$@" >/dev/null
}

# Any report fails the run; leaks included (scripts/lsan.supp lists system libraries' own).
export ASAN_OPTIONS="detect_leaks=1 abort_on_error=0 ${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1 halt_on_error=1 ${UBSAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp ${LSAN_OPTIONS:-}"

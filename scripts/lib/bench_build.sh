# Configures "$1" as the benchmarks' Release build. A fresh one leaves the tests out (the
# benchmarks build their own targets only); an existing one, as when BENCH_BUILD_DIR names a
# developer's build, keeps its own choice, so that its test binaries go on being rebuilt.
configure_bench_build() {
    local build=$1
    local tests=()
    [ -f "$build/CMakeCache.txt" ] || tests=(-DTESSERA_BUILD_TESTS=OFF)
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "${tests[@]}" \
        -DTESSERA_BUILD_BENCHMARKS=ON >"$build.cmake.log" 2>&1 || {
        cat "$build.cmake.log" >&2
        exit 1
    }
}

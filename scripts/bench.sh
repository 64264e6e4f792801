#!/usr/bin/env bash
# Builds the benchmarks in Release for the best SIMD level of this machine, runs them, and prints
# the ratios the project tracks: 2 threads against 1, and the widest kernels against the scalar
# ones on one thread (TESSERA_ISA=scalar caps the demo's kernels; medians of 5 repetitions), and
# the demo's fragment stage against its shader alone (tessera-shading-limit).
# Extra arguments go to the Google Benchmark binary of the SIMD build (e.g. --benchmark_filter=Fill).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
ensure_packages cmake make g++ libbenchmark-dev libspng-dev libjpeg62-turbo-dev libtinygltf-dev nlohmann-json3-dev libtinyobjloader-dev \
    libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri

build_for() {  # build_for DIR SIMD
    cmake -S . -B "$1" -DCMAKE_BUILD_TYPE=Release -DTESSERA_SIMD="$2" -DTESSERA_BUILD_TESTS=OFF \
        -DTESSERA_BUILD_BENCHMARKS=ON >/dev/null
    cmake --build "$1" -j"$(jobs)" --target tessera_bench tessera_memory_bench tessera-shading-limit >/dev/null
}
build_for build/bench auto

median_ms() {  # median_ms BINARY FILTER [ISA] -> the median real time in ms
    TESSERA_ISA=${3:-} "$1" --benchmark_filter="$2" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
        --benchmark_min_time=0.5 2>/dev/null | awk '/_median/ {print $2; exit}'
}

if [ $# -gt 0 ]; then
    exec build/bench/bench/tessera_bench "$@"
fi

echo "== Demo frame (1920x1080, ~33k triangles, shadow map 1024), all benchmarks =="
build/bench/bench/tessera_bench --benchmark_min_time=0.5
echo
echo "== Ratios (medians of 5) =="
one=$(median_ms build/bench/bench/tessera_bench 'BM_DemoFrame_Threads/1/')
two=$(median_ms build/bench/bench/tessera_bench 'BM_DemoFrame_Threads/2/')
scalar=$(median_ms build/bench/bench/tessera_bench 'BM_DemoFrame_Threads/1/' scalar)
awk -v a="$one" -v b="$two" -v s="$scalar" 'BEGIN {
    printf "1 thread %.1f ms, 2 threads %.1f ms: %.2fx\n", a, b, a / b
    printf "scalar kernels 1 thread %.1f ms, widest kernels 1 thread %.1f ms: %.2fx\n", s, a, s / a
}'
echo
echo "== One draw of 10 million triangles =="
build/bench/bench/tessera_memory_bench
echo
echo "== The demo's fragment stage against its shader alone (the shading-only limit) =="
build/bench/bench/shading_limit/tessera-shading-limit --rounds 9 demo

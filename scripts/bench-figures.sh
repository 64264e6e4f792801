#!/usr/bin/env bash
# The seed's figures, measured on this machine: demo frame time against threads (seed Fig. 5.2),
# batch size (Fig. 4.1), tile size and SIMD width; the stage shares; frame time and peak memory
# against triangle count and resolution, Tessera and (when tessera-gl-render builds) Mesa's
# llvmpipe on the same plots. Every point is the median over all timed frames of interleaved
# repeats. Plots: docs/images/perf_*.png (gnuplot); tables: build/bench-figures/*.md.
#
# Usage: scripts/bench-figures.sh [--quick] [--only SWEEPS] [--rounds R] [--frames F]
#   --quick        2 rounds of 4 frames, up to 1M triangles (about 6 minutes of measuring)
#   --only SWEEPS  comma-separated subset of: threads,stages,batch,tile,simd,triangles,resolution
# The default (5 rounds of 8 frames, up to 10M triangles) measures for about 15-20 minutes on a
# 2-core machine; the first run also builds a release configuration (one build serves every SIMD
# level: TESSERA_ISA picks the kernels).
# Environment: BENCH_BUILD_DIR overrides build/bench-figures, BENCH_IMAGES_DIR docs/images.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh

quick=0 only="" rounds="" frames=""
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) quick=1 ;;
        --only) only="$2"; shift ;;
        --only=*) only="${1#*=}" ;;
        --rounds) rounds="$2"; shift ;;
        --frames) frames="$2"; shift ;;
        -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
        *) echo "bench-figures.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
    esac
    shift
done
if [ "$quick" -eq 1 ]; then
    rounds=${rounds:-2} frames=${frames:-4} max_triangles=1000000
else
    rounds=${rounds:-5} frames=${frames:-8} max_triangles=10000000
fi

ensure_packages cmake make g++ libspng-dev libjpeg62-turbo-dev libtinygltf-dev nlohmann-json3-dev libtinyobjloader-dev libbenchmark-dev \
    libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri gnuplot-nox python3

root=${BENCH_BUILD_DIR:-build/bench-figures}
images=${BENCH_IMAGES_DIR:-docs/images}
mkdir -p "$root" "$images"

configure() {  # configure DIR SIMD [extra cmake args]
    local dir=$1 simd=$2
    shift 2
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DTESSERA_SIMD="$simd" \
        -DTESSERA_BUILD_TESTS=OFF "$@" >"$dir.cmake.log" 2>&1 || { cat "$dir.cmake.log" >&2; exit 1; }
}

echo "== Building (Release) into $root ==" >&2
start=$SECONDS
main=$root/release
configure "$main" auto -DTESSERA_BUILD_BENCHMARKS=ON
cmake --build "$main" -j"$(jobs)" --target tessera-render tessera-bench-scene >/dev/null
render=$main/tools/tessera-render/tessera-render
# The GL peer is optional: without GL/EGL (or when it does not build) the plots show Tessera only.
# (The target list is read whole: grep -q on a pipe would kill cmake with SIGPIPE.)
known_targets=$(cmake --build "$main" --target help 2>/dev/null || true)
gl=$main/bench/gl_peer/tessera-gl-render
if ! grep -qw tessera-gl-render <<<"$known_targets"; then
    echo "NOTE: tessera-gl-render is not part of this build (bench/gl_peer missing, or OpenGL/EGL" \
         "not found): the plots show Tessera only." >&2
    gl=""
elif ! cmake --build "$main" -j"$(jobs)" --target tessera-gl-render >"$main.gl-build.log" 2>&1; then
    echo "NOTE: tessera-gl-render failed to build (see $main.gl-build.log): the plots show" \
         "Tessera only." >&2
    gl=""
fi

# One point per ISA this CPU can run, all from the one build: TESSERA_ISA caps the kernels the
# binary picks (through a two-line wrapper, so plot_figures.py runs it as any binary).
cpu_flags=$(grep -m1 '^flags' /proc/cpuinfo)
simd_args=()
for level in scalar sse4 avx2 avx512; do
    case $level in
        sse4) need=sse4_1 ;; avx2) need=avx2 ;; avx512) need=avx512f ;; *) need="" ;;
    esac
    if [ -n "$need" ] && ! grep -qw "$need" <<<"$cpu_flags"; then
        echo "NOTE: this CPU lacks $need: no $level point" >&2
        continue
    fi
    wrapper=$root/render-$level.sh
    printf '#!/bin/sh\nTESSERA_ISA=%s exec "%s" "$@"\n' "$level" "$(realpath "$render")" >"$wrapper"
    chmod +x "$wrapper"
    simd_args+=(--simd "$level=$wrapper")
done
echo "   built in $((SECONDS - start)) s" >&2

scenes=$root/scenes
mkdir -p "$scenes"
[ -f "$scenes/demo.glb" ] || "$render" --size 64x64 --save-scene "$scenes/demo.glb" >/dev/null 2>&1

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
mesa=$(dpkg-query -W -f='${Version}' libgl1-mesa-dri 2>/dev/null || echo unknown)
machine="$cpu, $(nproc) hardware threads, Mesa $mesa"

echo "== Measuring: $rounds rounds of $frames frames per point ==" >&2
start=$SECONDS
python3 bench/plot_figures.py --render "$render" --gl "$gl" "${simd_args[@]}" \
    --scene-tool "$main/bench/scenes/tessera-bench-scene" --demo "$scenes/demo.glb" \
    --scenes-dir "$scenes" --out-dir "$root" --images-dir "$images" --rounds "$rounds" \
    --frames "$frames" --max-triangles "$max_triangles" --only "$only" --machine "$machine"
echo "   measured in $((SECONDS - start)) s; tables in $root/*.md, plots in $images/perf_*.png" >&2

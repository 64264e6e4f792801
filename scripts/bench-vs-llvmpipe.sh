#!/usr/bin/env bash
# Tessera side by side with Mesa's llvmpipe (OpenGL 3.3 through EGL, on the CPU) on the same
# scenes, sizes and thread counts: builds Release tessera-render, tessera-gl-render,
# tessera-compare-images and tessera-bench-scene, writes the scenes, runs both renderers with
# interleaved repeats and prints a markdown table (frame-time medians, ratio, identical pixels,
# PSNR). The table and the raw JSON go to build/bench-llvmpipe/.
#
# Usage: scripts/bench-vs-llvmpipe.sh [--quick] [--threads N] [--rounds R] [--contended]
#   --quick      2 rounds and fewer frames (a few minutes instead of about ten)
#   --threads N  worker threads for both renderers (default: all hardware threads)
#   --contended  also run both with one core kept busy by another process, and print each
#                renderer's slowdown (twice as long)
# Environment: BENCH_BUILD_DIR overrides the build directory (default build/bench-llvmpipe).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/bench_build.sh

quick=0
contended=()
threads=$(jobs)
rounds=5
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) quick=1 ;;
        --contended) contended=(--contended) ;;
        --threads) threads="$2"; shift ;;
        --threads=*) threads="${1#*=}" ;;
        --rounds) rounds="$2"; shift ;;
        --rounds=*) rounds="${1#*=}" ;;
        -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
        *) echo "bench-vs-llvmpipe.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
    esac
    shift
done
[ "$quick" -eq 1 ] && [ "$rounds" -eq 5 ] && rounds=2

ensure_packages cmake make g++ libspng-dev libjpeg62-turbo-dev libtinygltf-dev nlohmann-json3-dev libtinyobjloader-dev libbenchmark-dev \
    libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri assimp-testmodels python3

build=${BENCH_BUILD_DIR:-build/bench-llvmpipe}
echo "== Building (Release) into $build ==" >&2
configure_bench_build "$build"
cmake --build "$build" -j"$(jobs)" --target tessera-render tessera-bench-scene >/dev/null
render=$build/tools/tessera-render/tessera-render
scene_tool=$build/bench/scenes/tessera-bench-scene

# The GL peer and the image comparison are optional: without them (no GL/EGL, or they do not
# build) the table has Tessera's half only, and says so.
# (The target list is read whole: grep -q on a pipe would kill cmake with SIGPIPE.)
known_targets=$(cmake --build "$build" --target help 2>/dev/null || true)
optional() {  # optional TARGET -> prints the binary's path, or nothing with a NOTE on stderr
    local path=$build/bench/gl_peer/$1
    if ! grep -qw "$1" <<<"$known_targets"; then
        echo "NOTE: $1 is not part of this build (bench/gl_peer missing, or OpenGL/EGL not" \
             "found)." >&2
    elif ! cmake --build "$build" -j"$(jobs)" --target "$1" >"$build.$1.log" 2>&1; then
        echo "NOTE: $1 failed to build (see $build.$1.log)." >&2
    else
        echo "$path"
    fi
}
gl=$(optional tessera-gl-render)
compare=$(optional tessera-compare-images)
[ -n "$gl" ] || echo "NOTE: measuring Tessera only: the llvmpipe columns stay empty." >&2

echo "== Writing the scenes ==" >&2
scenes=$build/scenes
mkdir -p "$scenes"
[ -f "$scenes/demo.glb" ] || "$render" --size 64x64 --save-scene "$scenes/demo.glb" >/dev/null 2>&1
[ -f "$scenes/small-triangles.glb" ] ||
    "$scene_tool" small-triangles --triangles 1000000 --size 1920x1080 "$scenes/small-triangles.glb" >&2
[ -f "$scenes/instanced.glb" ] ||
    "$scene_tool" instanced --triangles 1000000 --instances 1000 --size 1920x1080 \
        "$scenes/instanced.glb" >&2
[ -f "$scenes/fill.glb" ] ||
    "$scene_tool" fill --layers 64 --size 3840x2160 "$scenes/fill.glb" >&2
[ -f "$scenes/fill-blended.glb" ] ||
    "$scene_tool" fill --layers 64 --blend --size 3840x2160 "$scenes/fill-blended.glb" >&2
[ -f "$scenes/lines.glb" ] ||
    "$scene_tool" lines --lines 10000 --size 1920x1080 "$scenes/lines.glb" >&2
[ -f "$scenes/alpha.glb" ] ||
    "$scene_tool" alpha --lines 10000 --size 1920x1080 "$scenes/alpha.glb" >&2

if [ "$quick" -eq 1 ]; then f_demo=5 f_small=3 f_fill=2; else f_demo=10 f_small=5 f_fill=3; fi
args=(--scene "demo=$scenes/demo.glb,1920x1080,$f_demo")
args+=(--scene "demo-msaa4=$scenes/demo.glb,1920x1080,$f_demo,--msaa 4")
engine=/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
if [ -f "$engine" ]; then
    args+=(--scene "2CylinderEngine=$engine,1920x1080,$f_demo")
else
    echo "NOTE: $engine not found (Debian package assimp-testmodels); skipping that scene" >&2
fi
args+=(--scene "small-triangles=$scenes/small-triangles.glb,1920x1080,$f_small")
args+=(--scene "instanced-1M=$scenes/instanced.glb,1920x1080,$f_small")
args+=(--scene "fill-64=$scenes/fill.glb,3840x2160,$f_fill")
args+=(--scene "fill-64-blended=$scenes/fill-blended.glb,3840x2160,$f_fill")
args+=(--scene "lines-10k=$scenes/lines.glb,1920x1080,$f_demo")
args+=(--scene "alpha-and-lines=$scenes/alpha.glb,1920x1080,$f_demo")

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
mesa=$(dpkg-query -W -f='${Version}' libgl1-mesa-dri 2>/dev/null || echo unknown)
machine="$cpu, $(nproc) hardware threads, Mesa $mesa"

echo "== Measuring: $rounds interleaved rounds, $threads threads ==" >&2
python3 bench/side_by_side.py --tessera "$render" --gl "$gl" --compare "$compare" \
    --rounds "$rounds" --threads "$threads" --out-dir "$build" --machine "$machine" \
    "${contended[@]}" "${args[@]}"
echo "Wrote $build/side_by_side.md and $build/side_by_side.json" >&2

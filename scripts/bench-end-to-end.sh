#!/usr/bin/env bash
# From command to picture: the whole process's wall time to a PNG file, and its peak memory, for
# tessera-render, the in-repo GL peer (tessera-gl-render on Mesa's llvmpipe) and F3D (Debian's
# f3d, on llvmpipe through xvfb-run), on the demo scene (saved as .glb), 2CylinderEngine and a
# large textured model (tessera-bench-scene textured: 500k triangles, a 4096x4096 texture).
# Each process loads the scene, renders one frame and writes the PNG; the programs take turns,
# round after round, and the table gives medians of /usr/bin/time's elapsed time and maximum
# resident set (for F3D that of its largest process: f3d itself, not Xvfb). F3D's time includes
# starting Xvfb, which is what it costs where there is no display (CI, containers).
#
# Usage: scripts/bench-end-to-end.sh [--rounds R] [--threads N] [--size WxH] [--settle S]
#   --rounds R   repeats of each (program, scene) (default 5)
#   --threads N  worker threads for all three (LP_NUM_THREADS for llvmpipe; default: all)
#   --size WxH   picture size (default 1920x1080)
#   --settle S   seconds of pause before each run (default 1; 0: none). A program that has just
#                freed hundreds of MB (F3D and its Xvfb, the GL peer) leaves the machine busy
#                for about a second after it exits; without the pause, whichever program runs
#                next is measured in that (docs/performance.md).
# Output: the markdown table on stdout and in build/bench-llvmpipe/end_to_end.md.
# Environment: BENCH_BUILD_DIR overrides the build directory (default build/bench-llvmpipe).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/bench_build.sh

rounds=5
threads=$(jobs)
size=1920x1080
settle=1
while [ $# -gt 0 ]; do
    case "$1" in
        --rounds) rounds="$2"; shift ;;
        --rounds=*) rounds="${1#*=}" ;;
        --threads) threads="$2"; shift ;;
        --threads=*) threads="${1#*=}" ;;
        --size) size="$2"; shift ;;
        --size=*) size="${1#*=}" ;;
        --settle) settle="$2"; shift ;;
        --settle=*) settle="${1#*=}" ;;
        -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
        *) echo "bench-end-to-end.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
    esac
    shift
done
width=${size%x*}
height=${size#*x}

ensure_packages cmake make g++ libspng-dev libjpeg62-turbo-dev libtinygltf-dev nlohmann-json3-dev libtinyobjloader-dev libbenchmark-dev \
    libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri assimp-testmodels python3 time f3d xvfb xauth

build=${BENCH_BUILD_DIR:-build/bench-llvmpipe}
echo "== Building (Release) into $build ==" >&2
configure_bench_build "$build"
cmake --build "$build" -j"$(jobs)" --target tessera-render tessera-bench-scene >/dev/null
render=$build/tools/tessera-render/tessera-render
scene_tool=$build/bench/scenes/tessera-bench-scene
gl=""
if cmake --build "$build" -j"$(jobs)" --target tessera-gl-render >"$build.gl.log" 2>&1; then
    gl=$build/bench/gl_peer/tessera-gl-render
else
    echo "NOTE: tessera-gl-render did not build (see $build.gl.log); its column stays empty." >&2
fi

echo "== Writing the scenes ==" >&2
scenes=$build/scenes
mkdir -p "$scenes"
[ -f "$scenes/demo.glb" ] || "$render" --size 64x64 --save-scene "$scenes/demo.glb" >/dev/null 2>&1
[ -f "$scenes/textured.glb" ] ||
    "$scene_tool" textured --triangles 500000 --texture-size 4096 "$scenes/textured.glb" >&2
list=("demo=$scenes/demo.glb" "textured=$scenes/textured.glb")
engine=/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
[ -f "$engine" ] && list=("${list[0]}" "2CylinderEngine=$engine" "${list[1]}")

out=$(mktemp -d "${TMPDIR:-/tmp}/tessera-e2e.XXXXXX")
trap 'rm -rf "$out"' EXIT
raw=$build/end_to_end.raw
: >"$raw"

# measure PROGRAM SCENE_NAME COMMAND...: one timed run, appended to the raw file.
measure() {
    local program=$1 name=$2
    shift 2
    rm -f "$out/picture.png"
    sleep "$settle"
    if ! /usr/bin/time -f "%e %M" -o "$out/time" "$@" >"$out/log" 2>&1 || [ ! -s "$out/picture.png" ]; then
        echo "NOTE: $program on $name failed:" >&2
        tail -3 "$out/log" >&2
        return 0
    fi
    echo "$program $name $(cat "$out/time")" >>"$raw"
}

for r in $(seq "$rounds"); do
    echo "== Round $r of $rounds ==" >&2
    for entry in "${list[@]}"; do
        name=${entry%%=*}
        file=${entry#*=}
        programs=(tessera f3d)
        [ -n "$gl" ] && programs=(tessera gl f3d)
        # A different order each round, so that no program always runs first or last.
        shift_by=$(( (r - 1) % ${#programs[@]} ))
        programs=("${programs[@]:shift_by}" "${programs[@]:0:shift_by}")
        for program in "${programs[@]}"; do
            case $program in
                tessera)
                    measure tessera "$name" "$render" "$file" --size "$size" --threads "$threads" \
                        --out "$out/picture.png" ;;
                gl)
                    measure gl "$name" env LP_NUM_THREADS="$threads" "$gl" "$file" --size "$size" \
                        --threads "$threads" --out "$out/picture.png" ;;
                f3d)
                    measure f3d "$name" env LP_NUM_THREADS="$threads" xvfb-run -a \
                        -s "-screen 0 ${width}x${height}x24" f3d "$file" \
                        --output "$out/picture.png" --resolution "$width,$height" ;;
            esac
        done
    done
done

python3 - "$raw" "$size" "$threads" "$rounds" "$settle" >"$build/end_to_end.md" <<'PY'
import statistics, sys
raw, size, threads, rounds, settle = sys.argv[1:]
runs = {}
for line in open(raw):
    program, scene, seconds, kib = line.split()
    runs.setdefault((scene, program), []).append((float(seconds), int(kib)))
scenes = list(dict.fromkeys(scene for scene, _ in runs))
def cell(scene, program):
    r = runs.get((scene, program))
    if not r: return None
    return statistics.median(s for s, _ in r), statistics.median(k for _, k in r) / 1024, len(r)
print(f"Whole process to PNG, {size}, {threads} threads, medians of {rounds} rounds, "
      f"{settle} s pause before each run (seconds; peak resident MiB):\n")
print("| scene | tessera-render | GL peer (llvmpipe) | F3D 1.3 (llvmpipe, Xvfb) | GL peer / tessera | F3D / tessera |")
print("| --- | ---: | ---: | ---: | ---: | ---: |")
for scene in scenes:
    t, g, f = (cell(scene, p) for p in ("tessera", "gl", "f3d"))
    fmt = lambda c: f"{c[0]:.2f} s, {c[1]:.0f} MiB" if c else "-"
    ratio = lambda c: f"{c[0] / t[0]:.2f}x" if c and t else "-"
    print(f"| {scene} | {fmt(t)} | {fmt(g)} | {fmt(f)} | {ratio(g)} | {ratio(f)} |")
PY
cat "$build/end_to_end.md"

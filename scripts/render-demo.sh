#!/usr/bin/env bash
# Builds tessera-render (Release) and renders the built-in demo scene to out/demo.png.
# Extra arguments go to tessera-render (e.g. --size 1280x720 --out other.png).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
ensure_packages cmake make g++ libspng-dev libjpeg62-turbo-dev libtinygltf-dev nlohmann-json3-dev libtinyobjloader-dev

build=build/release
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTESSERA_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(jobs)" --target tessera-render >/dev/null
mkdir -p out
"$build/tools/tessera-render/tessera-render" --out out/demo.png "$@"

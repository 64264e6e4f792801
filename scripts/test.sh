#!/usr/bin/env bash
# Builds Tessera with its tests and runs the whole suite (CTest). Installs what it needs.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
ensure_packages cmake make g++ libgtest-dev libstb-dev libtinygltf-dev libtinyobjloader-dev assimp-testmodels qemu-user libsdl2-dev xvfb xauth

build=build/test
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTESSERA_WERROR=ON >/dev/null
cmake --build "$build" -j"$(jobs)"
ctest --test-dir "$build" --output-on-failure -j"$(jobs)"

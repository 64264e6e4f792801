#!/usr/bin/env bash
# Installs the build into a scratch prefix and builds a separate project against it.
set -euo pipefail
# The consumer is compiled with the build's own compiler and flags (a sanitizer build's library
# needs the sanitizer runtime in the program that links it).
build_dir=$1 source_dir=$2 scratch=$3 cxx_flags=${4:-} linker_flags=${5:-} cxx=${6:-c++}
rm -rf "$scratch" && mkdir -p "$scratch"
cmake --install "$build_dir" --prefix "$scratch/prefix" >/dev/null
cmake -S "$source_dir/tests/install/consumer" -B "$scratch/build" \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$cxx_flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$linker_flags" >/dev/null
cmake --build "$scratch/build" >/dev/null
"$scratch/build/consumer" "$scratch/out.png"
test -s "$scratch/out.png"

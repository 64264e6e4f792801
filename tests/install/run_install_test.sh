#!/usr/bin/env bash
# Installs the build into a scratch prefix and builds a separate project against it; then checks
# that what a user's program reaches through the installed headers is only the public API: no
# header of the library's source tree, none of its private headers, no standard threading
# header.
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

fail() {
  echo "install test: $*" >&2
  exit 1
}
# Installed: the headers of include/tessera and nothing else.
installed=$(cd "$scratch/prefix/include" && find tessera -type f | sort)
expected=$(cd "$source_dir/include" && find tessera -type f | sort)
[ "$installed" = "$expected" ] || fail "installed headers differ from include/tessera"
# Reached by the consumer's main.cpp (the compiler's dependency file of the build above).
depfile=$(find "$scratch/build" -name 'main.cpp.o.d' | head -n 1)
[ -s "$depfile" ] || fail "no dependency file for main.cpp under $scratch/build"
deps=$(tr ' \\' '\n\n' <"$depfile" | grep -v '^$' | grep -v ':$')
echo "$deps" | grep -q "$scratch/prefix/include/tessera/tessera.h" ||
  fail "main.cpp did not include the installed tessera.h ($depfile)"
if echo "$deps" | grep -E "^($source_dir/include/|$source_dir/src/)"; then
  fail "main.cpp reached the headers above in the source tree instead of the installed ones"
fi
if echo "$deps" | grep -E '/(thread|mutex|condition_variable|shared_mutex|future|semaphore)$'; then
  fail "the public headers pull in the standard threading headers above"
fi
if echo "$deps" | grep -E '/(pipeline_context|thread_pool|draw_loop|memory_plan|binner|rasterizer|clip|triangle_setup)\.h$'; then
  fail "the public headers reach the library's private headers above"
fi
echo "install test: ok ($(echo "$deps" | grep -c '/include/tessera/') installed headers reached)"

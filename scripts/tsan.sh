#!/usr/bin/env bash
# Builds the fast pipeline's tests with ThreadSanitizer and runs them; the first data race
# reported stops the run with a non-zero exit. Installs what it needs.
# Usage: scripts/tsan.sh [gtest arguments, e.g. --gtest_filter=Order.*]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
ensure_packages cmake make g++ libgtest-dev

build=build/tsan
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS=-fsanitize=thread -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread \
    -DTESSERA_BUILD_TOOLS=OFF >/dev/null
cmake --build "$build" -j"$(jobs)" --target test_pipeline
# second_deadlock_stack: a lock-order report then shows both acquisitions, not just one.
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}" \
    "$build/tests/test_pipeline" "$@"

#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/README.md) with clang, ASan and UBSan, and runs each on a
# copy of its seed corpus and regressions (fuzz/corpus/<target>/, fuzz/regressions/<target>/).
# Fails on any crash, leak, sanitizer report, timeout, memory blow-up or pipeline mismatch, and
# prints the input that caused it (copy it to fuzz/regressions/<target>/, fuzz/README.md).
#
# Open-ended fuzzing, by hand: coverage-guided, with a random seed, so two runs try different
# inputs; CI does not run it (its verdict would depend on luck). CI replays the committed inputs
# and seeded variants of them instead (fuzz/CMakeLists.txt, label "fuzz").
#
# Usage: scripts/fuzz.sh [--merge] [seconds-per-target (default 60)] [target...]
#   targets: fuzz_gltf fuzz_obj fuzz_image fuzz_deflate fuzz_pipeline (default: all of them)
#   --merge: afterwards, add the new inputs that reach new code to fuzz/corpus/<target>/
#            (minimised by libFuzzer's -merge=1); without it the repository is not touched.
# Up to $FUZZ_PARALLEL targets (default: the number of cores, at most 2) run at a time. The
# build is scripts/asan.sh's (build/asan, scripts/lib/asan_build.sh): the test suite and the
# fuzz targets share one sanitizer configuration, so CI compiles the libraries once.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/asan_build.sh
ensure_packages "${asan_packages[@]}"

merge=0
if [ "${1:-}" = "--merge" ]; then
    merge=1
    shift
fi
seconds=60
if [[ "${1:-}" =~ ^[0-9]+$ ]]; then
    seconds=$1
    shift
fi
all_targets=(fuzz_gltf fuzz_obj fuzz_image fuzz_deflate fuzz_pipeline)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
    [[ " ${all_targets[*]} " == *" $t "* ]] || { echo "unknown fuzz target: $t" >&2; exit 2; }
done

# The longest input worth trying, per target: whole small scenes and images; a pipeline case
# (fuzz_pipeline.cpp) needs well under 1 KiB.
max_len() {
    case "$1" in
        fuzz_pipeline) echo 2048 ;;
        *) echo 65536 ;;
    esac
}

build=$asan_build
started=$(date +%s)
configure_asan_build
cmake --build "$build" -j"$(jobs)" --target "${targets[@]}"
built=$(date +%s)
echo "fuzz.sh: built in $((built - started)) s"

runs="$build/fuzz-runs"
run_target() {
    local t=$1 work="$runs/$1"
    rm -rf "$work"
    mkdir -p "$work/corpus" "$work/artifacts" "$work/tmp"
    cp fuzz/corpus/"$t"/* "$work/corpus/"
    find fuzz/regressions/"$t" -maxdepth 1 -type f -exec cp {} "$work/corpus/" \; 2>/dev/null || true
    local t0 rc=0
    t0=$(date +%s)
    # The targets' scratch files go under $work/tmp: a crash leaves nothing behind elsewhere.
    TMPDIR="$work/tmp" "$build/fuzz/$t" "$work/corpus" -max_total_time="$seconds" \
        -max_len="$(max_len "$t")" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$work/artifacts/" >"$work/log.txt" 2>&1 || rc=$?
    echo "$rc $(($(date +%s) - t0))" >"$work/result"
}

parallel=${FUZZ_PARALLEL:-$(jobs)}
[ "$parallel" -gt 2 ] && parallel=2
pids=()
for t in "${targets[@]}"; do
    run_target "$t" &
    pids+=($!)
    if [ ${#pids[@]} -ge "$parallel" ]; then
        wait "${pids[0]}"
        pids=("${pids[@]:1}")
    fi
done
wait

failed=0
for t in "${targets[@]}"; do
    work="$runs/$t"
    read -r rc elapsed <"$work/result"
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -1)
    artifacts=$(find "$work/artifacts" -type f ! -name 'slow-unit-*' | sort)
    if [ "$rc" -ne 0 ] || [ -n "$artifacts" ]; then
        failed=1
        echo "FAIL $t: exit status $rc after $elapsed s, ${execs:-?} executions; log $work/log.txt"
        grep -E "ERROR: |SUMMARY: |runtime error|disagree|Test unit written|failed with" \
            "$work/log.txt" | head -20 | sed 's/^/    /'
        for a in $artifacts; do echo "    input: $a"; done
        [ -z "$artifacts" ] && tail -20 "$work/log.txt" | sed 's/^/    /'
    else
        echo "ok   $t: ${execs:-?} executions in $elapsed s"
    fi
    if [ "$merge" -eq 1 ]; then
        "$build/fuzz/$t" -merge=1 -max_len="$(max_len "$t")" -timeout=10 -rss_limit_mb=2048 \
            fuzz/corpus/"$t" "$work/corpus" >>"$work/merge.txt" 2>&1 ||
            echo "    merge into fuzz/corpus/$t failed; see $work/merge.txt"
    fi
done
echo "fuzz.sh: $(( $(date +%s) - started )) s in all (build $((built - started)) s)"
exit "$failed"

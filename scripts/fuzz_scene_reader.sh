#!/usr/bin/env bash
# Fuzzes the scene reader for SECONDS seconds (first argument, default 60; further
# arguments go to the CMake configure step): builds the libFuzzer target with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer into build/fuzz (or
# $FUZZ_BUILD_DIR), seeds the corpus with every scene of benchmarks/scenes/ and the
# findings in tests/fuzz/regressions/, and runs it (one process). A finding (crash,
# leak, timeout, sanitizer report) is written to <build>/findings/ and fails the
# script: copy it into tests/fuzz/regressions/, fix the reader, and
# scene_reader_regression_test replays it from then on.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="${FUZZ_BUILD_DIR:-$root/build/fuzz}"
jobs="${JOBS:-$(nproc)}"
# The `sanitize` preset (clang, ASan + UBSan, BEAMCONTACT_FUZZ=ON): the same build as
# the sanitizer stage of scripts/run_tests.sh, which passes its folder here.
cmake -S "$root" --preset sanitize -B "$build" "${@:2}"
cmake --build "$build" -j "$jobs" --target scene_reader_fuzz

corpus="$build/corpus"
findings="$build/findings"
mkdir -p "$corpus" "$findings"
find "$root/benchmarks/scenes" -name '*.toml' -exec cp {} "$corpus/" \;
cp "$root"/tests/fuzz/regressions/* "$corpus/" 2>/dev/null || true
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
echo "fuzzing the scene reader for ${seconds} s (corpus $corpus, findings $findings)"
"$build/bin/scene_reader_fuzz" "$corpus" -dict="$root/tests/fuzz/scene.dict" \
  -max_total_time="$seconds" -max_len=8192 -timeout=20 -rss_limit_mb=2560 \
  -print_final_stats=1 \
  -artifact_prefix="$findings/"

#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UBSan (g++, -DDUALHEADING_SANITIZE=ON) in
# build-asan and runs the test suite through ctest. Slow (~15 min build on 2 cores): not part of CI.
# Usage: scripts/sanitize.sh [extra ctest args...]   env BUILD_DIR (default build-asan), JOBS (2)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-asan}
JOBS=${JOBS:-2}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=g++ \
  -DDUALHEADING_SANITIZE=ON -DDUALHEADING_BUILD_BENCHMARKS=OFF
cmake --build "$BUILD_DIR" -j"$JOBS"
# detect_leaks: the io parsers must not leak on the error paths either; halt_on_error makes any
# UBSan report fail the test that triggered it.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# fontconfig (used by cairo for plot text) keeps its caches until exit: not ours.
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan_suppressions.txt
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS" --timeout 1200 "$@"

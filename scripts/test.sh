#!/usr/bin/env bash
# Sets up, builds and runs every test (GoogleTest through CTest), then builds again with AddressSanitizer and
# UndefinedBehaviorSanitizer (build-asan/) and runs the fast tests there (issue 13: memory safety checked on
# every change; the long survey and kill tests run in the Release build only).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)" --timeout 900

# -O1 -g1 (line tables): a quicker build than -O2 -g with the same reports.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DFBSCHED_SANITIZE=ON -DFBSCHED_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan --parallel "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)" --timeout 900 \
  -E "$(cat scripts/slow_tests.txt | grep -v '^#' | paste -sd '|')"

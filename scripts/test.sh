#!/usr/bin/env bash
# Sets up and builds (Release, build/), then builds again with AddressSanitizer and UndefinedBehaviorSanitizer
# (build-asan/), and runs every test (GoogleTest through CTest, and pytest) once: the ones listed in
# scripts/release_only_tests.txt in the Release build (whole surveys and training runs, exact-result checks,
# MPI, the browser, Python), every other one under the sanitizers (issue 13: memory safety checked on every
# change; issue 29: each test once, so that CI takes about 20 minutes, not 45).
set -euo pipefail
cd "$(dirname "$0")/.."
release_only="$(grep -v '^#' scripts/release_only_tests.txt | paste -sd '|')"
scripts/setup.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)" --timeout 900 -R "$release_only"

# -O1 -g1 (line tables): a quicker build than -O2 -g with the same reports. No benchmarks (not tests).
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DFBSCHED_SANITIZE=ON -DFBSCHED_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan --parallel "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)" --timeout 900 -E "$release_only"

#!/usr/bin/env bash
# Fuzzing (issues 13 and 15): builds the libFuzzer targets with clang, ASan and UBSan into build-fuzz/ and runs each
# for SECONDS (default 600) from its seed corpus in fuzz/corpus/<target>/ (new inputs go to a scratch copy).
# Prints executions, executions per second, and crashes per target; a crash leaves its input in
# build-fuzz/crashes/<target>/. Usage: bench/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(config date csv db service service_writes too)
# clang's libFuzzer from Debian (not needed by the main build, so not in scripts/setup.sh).
for p in clang libclang-rt-14-dev; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null
    break
  fi
done
if [ ! -f build-fuzz/build.ninja ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFBSCHED_FUZZ=ON \
    -DFBSCHED_BUILD_TESTS=OFF -DFBSCHED_BUILD_BENCH=OFF >/dev/null
fi
cmake --build build-fuzz --parallel "$(nproc)" >/dev/null
for t in "${targets[@]}"; do
  work="$(mktemp -d)"
  cp -r "fuzz/corpus/$t/." "$work/"
  mkdir -p "build-fuzz/crashes/$t"
  log="build-fuzz/fuzz_$t.log"
  set +e
  "build-fuzz/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/crashes/$t/" "$work" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -E "stat::number_of_executed_units" "$log" | awk '{print $2}')
  rate=$(grep -E "stat::average_exec_per_sec" "$log" | awk '{print $2}')
  crashes=$(find "build-fuzz/crashes/$t" -type f | wc -l)
  echo "fuzz_$t: ${seconds} s, ${execs:-?} executions (${rate:-?}/s), exit ${rc}, ${crashes} crash inputs (log ${log})"
  rm -rf "$work"
done

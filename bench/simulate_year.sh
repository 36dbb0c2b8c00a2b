#!/usr/bin/env bash
# Wall time and peak memory of a default simulation (issue 5 speed targets: one year < 60 s, ten years < 10 min,
# memory < 2 GiB). Usage: bench/simulate_year.sh [YEARS] (default 1). Needs a Release build in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
years="${1:-1}"
out="$(mktemp -d)/survey.db"
/usr/bin/time -v build/fbsched simulate --years "$years" --quiet --out "$out" 2> "$out.time"
grep -E "Elapsed|Maximum resident" "$out.time"
ls -l "$out" | awk '{print "database bytes:", $5}'
build/fbsched simulate --years "$years" --resume --out "$out" 2>/dev/null | head -20
rm -rf "$(dirname "$out")"

#!/usr/bin/env bash
# Wall time and peak memory of a default simulation (issue 5 speed targets: one year < 60 s, ten years < 10 min,
# memory < 2 GiB), its summary, and (issue 12) the paper's Tables 5 and 6 beside its own (metrics --paper at
# nside 64). Usage: bench/simulate_year.sh [YEARS] [CONFIG] (default 1 year, the default configuration). Needs
# a Release build in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
years="${1:-1}"
config=()
[ -n "${2:-}" ] && config=(--config "$2")
out="$(mktemp -d)/survey.db"
/usr/bin/time -v build/fbsched "${config[@]}" simulate --years "$years" --quiet --out "$out" 2> "$out.time"
grep -E "Elapsed|Maximum resident" "$out.time"
ls -l "$out" | awk '{print "database bytes:", $5}'
build/fbsched "${config[@]}" simulate --years "$years" --resume --out "$out" 2>/dev/null | head -20
build/fbsched "${config[@]}" metrics "$out" --paper | sed -n '/^Beside the paper/,$p'
rm -rf "$(dirname "$out")"

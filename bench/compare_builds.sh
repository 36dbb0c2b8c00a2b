#!/usr/bin/env bash
# Two builds side by side (issue 29): the same job run by an older fbsched and by this one, alternated
# (old, new, old, new, ...) so that a noisy machine weighs on both alike, with the medians of wall time, CPU
# time and peak memory, their ratios (new / old), and whether the two wrote the same database (cmp).
# Usage: bench/compare_builds.sh OLD_FBSCHED [NEW_FBSCHED] [RUNS] [JOB]
#   OLD_FBSCHED  an older build's fbsched, e.g. from `git worktree add /tmp/base 10c85ea` and
#                `cmake -S /tmp/base -B /tmp/base/build -G Ninja -DCMAKE_BUILD_TYPE=Release
#                 -DFBSCHED_BUILD_TESTS=OFF -DFBSCHED_BUILD_PYTHON=OFF && ninja -C /tmp/base/build fbsched`
#   NEW_FBSCHED  default build/fbsched;  RUNS  runs of each, default 7
#   JOB          nights90 (default: `simulate --nights 90`), years10, ensemble (4 realisations x 60 nights),
#                or ensemble16 (16 realisations x 1 year, issue 29's ensemble figure: ~7 min a pair of runs)
set -euo pipefail
cd "$(dirname "$0")/.."
old="${1:?usage: bench/compare_builds.sh OLD_FBSCHED [NEW_FBSCHED] [RUNS] [JOB]}"
new="${2:-build/fbsched}"
runs="${3:-7}"
job="${4:-nights90}"
for b in "$old" "$new"; do
  [[ -x "$b" ]] || { echo "compare_builds: '$b' is not an executable fbsched" >&2; exit 2; }
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "compare_builds: RUNS must be a positive whole number, not '$runs'" >&2; exit 2; }
case "$job" in
  nights90) args=(simulate --nights 90 --quiet --force --out) ;;
  years10) args=(simulate --years 10 --quiet --force --out) ;;
  ensemble) args=(ensemble --realisations 4 --nights 60 --out) ;;
  ensemble16) args=(ensemble --realisations 16 --years 1 --out) ;;
  *) echo "compare_builds: JOB is nights90, years10, ensemble or ensemble16, not '$job'" >&2; exit 2 ;;
esac
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
times="$work/times.csv"
echo "build,wall_s,cpu_s,peak_kb" > "$times"
for ((k = 0; k < runs; ++k)); do
  for which in old new; do
    bin=$old
    [[ $which == new ]] && bin=$new
    out="$work/$which"
    rm -rf "$out" "$out.db"
    target="$out.db"
    [[ $job == ensemble* ]] && target="$out"
    /usr/bin/time -f "$which,%e,%U %S,%M" -o "$work/t" "$bin" "${args[@]}" "$target" > /dev/null 2> "$work/err" ||
      { echo "compare_builds: the $which build failed: $(tail -1 "$work/err")" >&2; exit 1; }
    awk -F, '{split($3, c, " "); print $1 "," $2 "," c[1] + c[2] "," $4}' "$work/t" >> "$times"
  done
done
same="differ"
if [[ $job == ensemble* ]]; then
  cmp -s "$work/old/summary.json" "$work/new/summary.json" && same="identical (summary.json)"
else
  cmp -s "$work/old.db" "$work/new.db" && same="identical"
fi
python3 - "$times" "$job" "$runs" "$same" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
med = {b: {k: statistics.median(float(r[k]) for r in rows if r["build"] == b) for k in ("wall_s", "cpu_s", "peak_kb")}
       for b in ("old", "new")}
print(f"{sys.argv[2]}: {sys.argv[3]} alternating runs each, medians")
for b in ("old", "new"):
    m = med[b]
    print(f"  {b}: wall {m['wall_s']:.2f} s, cpu {m['cpu_s']:.2f} s, peak {m['peak_kb'] / 1024:.1f} MB")
print(f"  new / old: wall {med['new']['wall_s'] / med['old']['wall_s']:.3f}, cpu {med['new']['cpu_s'] / med['old']['cpu_s']:.3f}")
print(f"  outputs: {sys.argv[4]}")
PY

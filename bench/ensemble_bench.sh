#!/usr/bin/env bash
# Issue 16's measurement: N one-year realisations as one ensemble on this machine's threads against N times a
# lone `fbsched simulate` of one year (timed once, seed 1), with peak memory of each, and the spread across
# seeds (standard deviation) of the headline figures from the ensemble's summary.json. Usage:
# bench/ensemble_bench.sh [N] [YEARS] (default 16 realisations of 1 year). Needs a Release build in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-16}"
years="${2:-1}"
work="$(mktemp -d)"
/usr/bin/time -v build/fbsched simulate --years "$years" --quiet --out "$work/one.db" 2> "$work/one.time"
one_s=$(grep "Elapsed" "$work/one.time" | awk '{print $NF}' | awk -F: '{ if (NF == 3) print $1*3600+$2*60+$3; else print $1*60+$2 }')
one_kb=$(grep "Maximum resident" "$work/one.time" | awk '{print $NF}')
/usr/bin/time -v build/fbsched ensemble --realisations "$n" --years "$years" --out "$work/ens" --quiet \
  2> "$work/ens.time"
ens_s=$(grep "Elapsed" "$work/ens.time" | awk '{print $NF}' | awk -F: '{ if (NF == 3) print $1*3600+$2*60+$3; else print $1*60+$2 }')
ens_kb=$(grep "Maximum resident" "$work/ens.time" | awk '{print $NF}')
echo "one simulate of $years year(s): ${one_s} s, peak ${one_kb} kB"
echo "ensemble of $n: ${ens_s} s, peak ${ens_kb} kB, threads $(nproc)"
awk -v a="$ens_s" -v b="$one_s" -v n="$n" 'BEGIN { printf "ensemble / (%d x one run) = %.3f; per realisation %.1f s\n", n, a / (n * b), a / n }'
/usr/bin/python3 - "$work/ens/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = s["figures"]
print(f"spread across {s['realisations']} seeds (mean, std, 95% interval of the mean):")
names = ["visits", "open_shutter_fraction", "median_airmass", "regions.WFD.pair_fraction_median"] + \
        [f"regions.WFD.{b}.coadd_median" for b in "ugrizy"]
for k in names:
    if k in f and f[k]["n"]:
        e = f[k]
        print(f"  {k:36s} {e['mean']:12.4f} {e['std']:10.4f}  [{e['ci95'][0]:.4f}, {e['ci95'][1]:.4f}]")
PY
rm -rf "$work"

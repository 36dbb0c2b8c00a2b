#!/usr/bin/env bash
# The twilight near-Sun survey's figures and cost (issue 26): config/baseline.yaml with and without it, the
# same weather seeds (paired), one year each; prints its visits a year, solar elongation and airmass, and the
# paired change of the WFD co-added depths with 95% intervals (Student t over the seeds).
# Usage: bench/twilight.sh [OUT_DIR] [SEEDS] [YEARS]   (build first; defaults bench/out/twilight 4 1)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-bench/out/twilight}"
seeds="${2:-4}"
years="${3:-1}"
mkdir -p "$out"
off="$out/baseline_without_twilight.yaml"
python3 - config/baseline.yaml "$off" <<'PY'
import sys
s = open(sys.argv[1]).read()
key = "twilight_near_sun:\n"
assert key in s
s = s.replace("  enabled: true\n  night_every: 4\n", "  enabled: false\n  night_every: 4\n", 1)
open(sys.argv[2], "w").write(s)
PY
build/fbsched --config "$off" ensemble --out "$out/ensemble" --realisations "$seeds" --years "$years" \
  --compare config/baseline.yaml --quiet
python3 - "$out/ensemble/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
b, d = s["figures_compare"], s["compare"]
def f(k):
    x = b[k]
    return f"{x['mean']:.2f} [{x['ci95'][0]:.2f}, {x['ci95'][1]:.2f}]"
t = "twilight_near_sun."
n = s["nights"]
print(f"{len(s['seeds'])} seeds x {n} nights")
print(f"twilight near-Sun visits: {b[t + 'visits']['mean']:.0f} per run, {b[t + 'visits_per_year']['mean']:.0f} a year")
print("solar elongation median / p90 (deg):", f(t + "solar_elongation_median_deg"), "/", f(t + "solar_elongation_p90_deg"))
print("airmass median / p90:", f(t + "airmass_median"), "/", f(t + "airmass_p90"))
for k in ["visits", "open_shutter_fraction"] + [f"regions.WFD.{x}.coadd_median" for x in "ugrizy"]:
    x = d[k]
    print(f"with - without, {k}: {x['diff_mean']:+.4f} [{x['ci95'][0]:+.4f}, {x['ci95'][1]:+.4f}]"
          f"{' significant' if x['significant'] else ''}")
PY

#!/usr/bin/env bash
# Ten years of config/baseline.yaml (issue 25) and the figures the issue judges it by: wall time and peak
# memory, fOArea and fONv (SRD), WFD co-added depth medians against the v5.0 baseline, the share of
# same-night pairs in two bands and their median gap, deep drilling's share and bands per field, rolling's
# high/low season ratios and the strips' depth spread, the rotator's spread, the open-shutter fraction.
# Usage: [FBSCHED_CONFIG=file.yaml] bench/baseline.sh [OUT_DIR] [YEARS]   (build first: scripts/setup.sh or cmake --build build)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-bench/out/baseline}"
years="${2:-10}"
cli=build/fbsched
cfg="${FBSCHED_CONFIG:-config/baseline.yaml}"  # or another configuration, judged by the same figures
mkdir -p "$out"
/usr/bin/time -v "$cli" --config "$cfg" simulate --years "$years" --out "$out/baseline.db" --force --quiet \
  2> "$out/time.txt"
"$cli" --config "$cfg" metrics --json "$out/baseline.db" > "$out/metrics.json"
wall=$(grep "Elapsed (wall clock)" "$out/time.txt" | awk '{print $NF}')
rss=$(grep "Maximum resident" "$out/time.txt" | awk '{print $NF}')
rot=$(sqlite3 "$out/baseline.db" "SELECT printf('%.1f to %.1f deg, %d distinct', min(rotTelPos), max(rotTelPos), count(DISTINCT round(rotTelPos, 3))) FROM observations")
python3 - "$out/metrics.json" "$wall" "$rss" "$rot" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
wall, rss, rot = sys.argv[2], int(sys.argv[3]), sys.argv[4]
v50 = {"u": 25.53, "g": 26.81, "r": 26.89, "i": 26.39, "z": 25.72, "y": 24.76}  # REFERENCE.md section 12
print(f"wall {wall}, peak memory {rss / 1048576:.2f} GiB, {m['visits']} visits")
print(f"open-shutter fraction {m['open_shutter_fraction']:.3f} (target >= 0.70)")
print(f"fOArea {m['srd']['fo_area_deg2']:.0f} deg2 (target >= 18000), fONv {m['srd']['fo_nv']:.0f} (target >= 825)")
wfd = m["regions"]["WFD"]
print("WFD co-added depth median (ours / v5.0): " + ", ".join(
    f"{b} {wfd[b]['coadd_median']:.2f}/{v50[b]:.2f}" for b in "ugrizy"))
p = m["pairs"]
print(f"pairs in two bands {p['two_band_share']:.3f} (target >= 0.80), gap median {p['gap_median_min']:.1f} min (33 +- 10)")
dd = m["dd_visits"]
total = sum(f["total"] for f in dd.values())
print(f"deep drilling {total / m['visits']:.3f} of visits (target 0.05-0.08); bands per field: " + ", ".join(
    f"{k} {sum(1 for b in 'ugrizy' if f[b] > 0)}" for k, f in sorted(dd.items())))
r = m.get("rolling")
if r:
    print(f"rolling: high/uniform {r['high_to_uniform']}, low/uniform {r['low_to_uniform']} "
          f"(targets >= 1.5, <= 0.5); strips' r depth spread {r['strip_r_coadd_spread']}")
print(f"rotator: {rot}")
PY

#!/usr/bin/env bash
# Targets of opportunity at the production scheduler's rates (issue 26): events drawn by `fbsched too-events`
# (rubin_scheduler targetofo/gen_events.py rates: GW cases A-E, BBH and lensed BNS x3 over O5, 160 neutrino
# and 900 solar-system alerts per ten years), then
#   1. ten years of config/baseline.yaml with them: the ToO figures of `fbsched metrics`;
#   2. their cost: one year inside O5 (from 2028-01-01, when the GW alerts come) under SEEDS paired weather
#      seeds, the baseline with and without the events, WFD co-added depth changes with 95% intervals.
# Usage: bench/too.sh [OUT_DIR] [SEEDS] [SKIP_TEN_YEARS]   (build first; defaults bench/out/too 4 0)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-bench/out/too}"
seeds="${2:-4}"
skip10="${3:-0}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
fb=build/fbsched
with_events() {  # baseline.yaml plus too.events = $1, into $2
  { cat config/baseline.yaml; printf '\ntoo: {events: "%s"}\n' "$1"; } > "$2"
}
if [ "$skip10" != 1 ]; then
  $fb --config config/baseline.yaml too-events --seed 1 --years 10 --out "$out/events_10y.json"
  with_events "$out/events_10y.json" "$out/baseline_too_10y.yaml"
  /usr/bin/time -v $fb --config "$out/baseline_too_10y.yaml" simulate --years 10 --seed 1 --force \
    --out "$out/baseline_too_10y.db" > "$out/simulate_10y.txt" 2> "$out/time_10y.txt"
  tail -3 "$out/simulate_10y.txt"
  grep -E "Elapsed|Maximum resident" "$out/time_10y.txt"
  $fb metrics "$out/baseline_too_10y.db" --json > "$out/metrics_10y.json"
  $fb metrics "$out/baseline_too_10y.db" | grep -E "ToO|twilight|fOArea|fONv|open-shutter|^  visits"
  python3 - "$out/metrics_10y.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))["too"]
e = t["events"]
print(f"ten years: {e['events']} events, {e['observable']} observable before expiry, "
      f"{e['observable_at_alert']} at alert; of those {e['first_visit_within_1h_of_alert']} "
      f"({e['first_visit_within_1h_of_alert'] / max(1, e['observable_at_alert']):.2f}) seen within 1 h; "
      f"{e['begun']} followed up, {e['completed']} sequences completed "
      f"({e['completed'] / max(1, e['begun']):.2f} of those begun); "
      f"ToO time {100 * t['time_share']:.2f} percent")
for k, c in sorted(t["by_kind"].items()):
    print(f"  {k:18s} events {c['events']:4d} observable {c['observable']:4d} at alert {c['observable_at_alert']:4d} "
          f"within 1 h {c['first_visit_within_1h_of_alert']:4d} begun {c['begun']:4d} completed {c['completed']:4d} "
          f"delay median {c['first_visit_delay_median_h'] if c['first_visit_delay_median_h'] is not None else float('nan'):.2f} h")
PY
fi
start=2028-01-01T12:00:00
$fb --config config/baseline.yaml too-events --seed 1 --start "$start" --years 1 --out "$out/events_o5_1y.json"
with_events "$out/events_o5_1y.json" "$out/baseline_too_1y.yaml"
$fb --config config/baseline.yaml ensemble --out "$out/ensemble" --realisations "$seeds" --years 1 \
  --start "$start" --compare "$out/baseline_too_1y.yaml" --quiet
python3 - "$out/ensemble/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
b, d = s["figures_compare"], s["compare"]
print(f"{len(s['seeds'])} seeds x {s['nights']} nights from 2028-01-01")
for k in ["too.visits", "too.time_share", "too.events.events", "too.events.begun", "too.events.completed"]:
    if k in b:
        x = b[k]
        print(f"with events, {k}: {x['mean']:.4f} [{x['ci95'][0]:.4f}, {x['ci95'][1]:.4f}]")
for k in ["visits", "open_shutter_fraction"] + [f"regions.WFD.{x}.coadd_median" for x in "ugrizy"]:
    x = d[k]
    print(f"with - without, {k}: {x['diff_mean']:+.4f} [{x['ci95'][0]:+.4f}, {x['ci95'][1]:+.4f}]"
          f"{' significant' if x['significant'] else ''}")
PY

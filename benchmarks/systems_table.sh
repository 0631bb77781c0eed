#!/usr/bin/env bash
# What each system and frequency adds on the bundled real pair: availability,
# heading and pitch RMSE against the RTK reference (193.028 deg, 0.555 deg),
# mean reported sigma and time, per --systems / --frequencies, in both modes.
# Usage: benchmarks/systems_table.sh [BUILD_DIR]   (default build)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DH=${1:-$ROOT/build}/bin/dualheading
D=$ROOT/data/real/septentrio_static_1m
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
echo "| mode | systems | frequencies | fixed | heading RMSE [deg] | pitch RMSE [deg] | mean sigma_heading [deg] | ms/epoch |"
echo "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |"
for mode in instantaneous continuous; do
  for sys in G E C GE GEC GECJ R GR GECJR; do
    for freq in single all; do
      csv=$OUT/$mode-$sys-$freq.csv
      ms=$("$DH" solve --base "$D/base.obs" --rover "$D/rover.obs" --nav "$D/base.nav" \
        --baseline-length 0.9902 --systems "$sys" --frequencies "$freq" --mode "$mode" \
        --output "$csv" 2>&1 | sed -n 's/.*(\([0-9.]*\) ms per epoch).*/\1/p')
      python3 - "$csv" "$mode" "$sys" "$freq" "$ms" <<'PY'
import csv, math, sys
path, mode, systems, freq, ms = sys.argv[1:]
rows = list(csv.DictReader(open(path)))
fixed = [r for r in rows if r["status"] == "fixed"]
def rmse(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else float("nan")
h = [math.remainder(float(r["heading_deg"]) - 193.028, 360.0) for r in fixed]
p = [float(r["pitch_deg"]) - 0.555 for r in fixed]
s = sum(float(r["sigma_heading_deg"]) for r in fixed) / len(fixed) if fixed else float("nan")
print(f"| {mode} | {systems} | {freq} | {len(fixed)}/{len(rows)} | {rmse(h):.3f} | {rmse(p):.3f} | {s:.3f} | {ms} |")
PY
    done
  done
done

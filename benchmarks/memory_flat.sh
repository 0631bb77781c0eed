#!/usr/bin/env bash
# Memory flatness of `dualheading solve`: peak RSS (/usr/bin/time -v) on a
# 1-minute and on a long (default 1-hour) 10 Hz simulated pair must agree
# within TOLERANCE_MB (default 5), i.e. solve streams epochs and keeps no
# per-epoch state. Exits 1 when it does not.
#
# Usage: benchmarks/memory_flat.sh [BUILD_DIR]   (or env BUILD_DIR; default build)
# Env: LONG_DURATION_S (default 3600), TOLERANCE_MB (default 5),
#      WITH_RTKLIB=1 also measures rnx2rtkp (which loads whole files) on both.
# The simulated logs (GPS L1 C/A + L2 P, 10 Hz, 1 m static; about 45 MB per
# file per hour) go to benchmarks/out/memory and are deleted afterwards.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${1:-${BUILD_DIR:-build}}
[[ $BUILD_DIR = /* ]] || BUILD_DIR=$ROOT/$BUILD_DIR
DH=$BUILD_DIR/bin/dualheading
OUT=${OUT_DIR:-$ROOT/benchmarks/out/memory}
LONG_DURATION_S=${LONG_DURATION_S:-3600}
TOLERANCE_MB=${TOLERANCE_MB:-5}
NAV=$ROOT/data/real/septentrio_static_1m/base.nav
[[ -x $DH ]] || { echo "memory_flat.sh: $DH not found; build first" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "memory_flat.sh: needs /usr/bin/time (package time)" >&2; exit 2; }
mkdir -p "$OUT"
trap 'rm -rf "$OUT"/short "$OUT"/long' EXIT

peak_kb() {  # log of /usr/bin/time -v
  awk -F: '/Maximum resident set size/{gsub(/ /, "", $2); print $2}' "$1"
}

declare -A RSS SECONDS_RUN EPOCHS
for run in short long; do
  duration=60
  [[ $run == long ]] && duration=$LONG_DURATION_S
  cat >"$OUT/$run.json" <<EOF
{
  "description": "memory benchmark: static 1 m, GPS L1/L2, 10 Hz, $duration s",
  "platform": {"lat_deg": 35.1347, "lon_deg": 136.9776, "height_m": 105.0, "baseline_length_m": 1.0},
  "motion": {"kind": "static", "heading_deg": 193.0, "pitch_deg": 0.5},
  "time": {"start": "2024-06-24 08:20:00", "duration_s": $duration, "rate_hz": 10},
  "noise": {"phase_sigma_m": 0.003, "code_sigma_m": 0.5, "doppler_sigma_hz": 0.05},
  "signals": {"G": ["1C", "2W"]},
  "elevation_mask_deg": 10,
  "seed": 5
}
EOF
  /usr/bin/time -f "%e s, %M KB" -o "$OUT/$run.simtime" "$DH" simulate --nav "$NAV" \
    --scenario "$OUT/$run.json" --out-dir "$OUT/$run" >/dev/null
  echo "$run: simulated $duration s at 10 Hz in $(cat "$OUT/$run.simtime");" \
    "$(du -m "$OUT/$run/base.obs" | cut -f1) MB per RINEX file"
  /usr/bin/time -v -o "$OUT/$run.time" "$DH" solve --base "$OUT/$run/base.obs" \
    --rover "$OUT/$run/rover.obs" --nav "$NAV" --baseline-length 1.0 --systems G \
    --output "$OUT/$run.csv" 2>"$OUT/$run.stderr"
  RSS[$run]=$(peak_kb "$OUT/$run.time")
  EPOCHS[$run]=$(($(wc -l <"$OUT/$run.csv") - 1))
  SECONDS_RUN[$run]=$(awk -F': ' '/Elapsed \(wall clock\)/{print $2}' "$OUT/$run.time")
  printf '%s: solve %d epochs, wall %s, peak RSS %d KB (%.1f MB); %s\n' "$run" "${EPOCHS[$run]}" \
    "${SECONDS_RUN[$run]}" "${RSS[$run]}" "$(awk -v k="${RSS[$run]}" 'BEGIN{print k/1024}')" \
    "$(grep -m1 '^epochs' "$OUT/$run.stderr" || true)"
  if [[ ${WITH_RTKLIB:-0} == 1 ]]; then
    sed -e 's/^pos1-navsys .*/pos1-navsys        =1/' -e 's/^pos1-frequency .*/pos1-frequency     =l1+2/' \
      "$ROOT/benchmarks/rtklib_movingbase.conf" >"$OUT/rtklib.conf"
    /usr/bin/time -v -o "$OUT/$run.rtktime" rnx2rtkp -k "$OUT/rtklib.conf" -o "$OUT/$run.pos" \
      "$OUT/$run/rover.obs" "$OUT/$run/base.obs" "$NAV" 2>/dev/null
    printf '%s: rnx2rtkp wall %s, peak RSS %d KB\n' "$run" \
      "$(awk -F': ' '/Elapsed \(wall clock\)/{print $2}' "$OUT/$run.rtktime")" \
      "$(peak_kb "$OUT/$run.rtktime")"
  fi
  rm -rf "${OUT:?}/$run"
done

diff_kb=$((RSS[long] - RSS[short]))
printf 'peak RSS short %d KB, long %d KB, difference %+d KB (tolerance %d MB)\n' "${RSS[short]}" \
  "${RSS[long]}" "$diff_kb" "$TOLERANCE_MB"
if ((${diff_kb#-} > TOLERANCE_MB * 1024)); then
  echo "FAIL: peak RSS grows with the run length"
  exit 1
fi
echo "PASS: peak RSS is flat in the run length"

#!/usr/bin/env bash
# Whole-run speed and accuracy of `dualheading solve` against RTKLIB's
# rnx2rtkp in moving-base mode, on the same files:
#   (a) the bundled real Septentrio pair (301 epochs, 0.9902 m, 193.028 deg),
#       GPS L1 only and all systems (G E J C, every band both logs carry);
#   (b) a long simulated 10 Hz multi-GNSS pair (LONG_DURATION_S, default 600 s);
#   (c) growth of the time per epoch with signals (real pair) and with the
#       baseline length (short simulated 0.5 / 1 / 2 m runs).
# Every run is timed by benchmarks/timed_run.py (wall seconds, peak RSS, user
# + system CPU seconds, microsecond resolution); the short real-pair runs are
# repeated REAL_RUNS times (default 5) and their medians taken, the others run
# once. The machine is shared, so read the ratios rather than the absolutes,
# and on a loaded machine the CPU ratio (wall time there is mostly waiting
# for a core).
#
# Usage: benchmarks/compare_rtklib.sh [BUILD_DIR]   (or env BUILD_DIR; default build)
# Builds nothing: expects BUILD_DIR/bin/dualheading. Installs rtklib with
# apt-get when rnx2rtkp is missing. Scratch goes to benchmarks/out/compare
# (gitignored). Env: LONG_DURATION_S (0 skips part b), SKIP_GROWTH=1 skips c.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${1:-${BUILD_DIR:-build}}
[[ $BUILD_DIR = /* ]] || BUILD_DIR=$ROOT/$BUILD_DIR
DH=$BUILD_DIR/bin/dualheading
OUT=${OUT_DIR:-$ROOT/benchmarks/out/compare}
LONG_DURATION_S=${LONG_DURATION_S:-600}
CONF=$ROOT/benchmarks/rtklib_movingbase.conf
REAL=$ROOT/data/real/septentrio_static_1m
REAL_LENGTH_M=0.9902
REAL_HEADING_DEG=193.028
NAV=$REAL/base.nav

if [[ ! -x $DH ]]; then
  echo "compare_rtklib.sh: $DH not found; build first (cmake --build $BUILD_DIR --target dualheading)" >&2
  exit 2
fi
command -v rnx2rtkp >/dev/null || "$ROOT/scripts/install_missing.sh" rtklib
REAL_RUNS=${REAL_RUNS:-5}
RUNS=1  # repeats of each timed run in the current part
mkdir -p "$OUT"

# RTKLIB options variant: navsys bitmask (1 GPS, 8 GAL, 16 QZS, 32 BDS), frequency
# (l1, l1+2, l1+2+3), armode (instantaneous, continuous), baseline length (0 = no
# constraint). rnx2rtkp 2.4.3 b34 ignores -sys when -k is given, so every choice
# is written into a copy of the options file rather than passed as a flag.
rtk_conf() {  # name navsys frequency armode baselen
  local f=$OUT/$1.conf sig=0
  [[ $5 != 0 ]] && sig=0.005
  sed -e "s/^pos1-navsys .*/pos1-navsys        =$2/" \
      -e "s/^pos1-frequency .*/pos1-frequency     =$3/" \
      -e "s/^pos2-armode .*/pos2-armode        =$4/" \
      -e "s/^pos2-baselen .*/pos2-baselen       =$5/" \
      -e "s/^pos2-basesig .*/pos2-basesig       =$sig/" "$CONF" >"$f"
  echo "$f"
}

# Evaluates one output against the truth (a constant heading or a truth.csv):
# prints "epochs fixed avail_pct rms_deg p95_deg max_deg n_gt1deg".
evaluate() {  # kind(dh|rtk) file truth [input_epochs]
  python3 - "$@" <<'PY'
import csv, math, sys
kind, path, truth = sys.argv[1:4]
n_input = int(sys.argv[4]) if len(sys.argv) > 4 else None
ref = None
if truth.endswith('.csv'):
    ref = {}
    with open(truth) as f:
        for r in csv.DictReader(f):
            ref[round(float(r['tow_s']) * 1000)] = float(r['heading_deg'])
else:
    const = float(truth)
rows = []  # (tow, fixed, heading)
if kind == 'dh':
    with open(path) as f:
        for r in csv.DictReader(f):
            fixed = r['status'] == 'fixed'
            rows.append((float(r['tow_s']), fixed, float(r['heading_deg']) if fixed else None))
else:
    with open(path) as f:
        for line in f:
            if line.startswith('%') or not line.strip():
                continue
            p = line.split()
            fixed = int(p[5]) == 1
            e, n = float(p[2]), float(p[3])
            rows.append((float(p[1]), fixed, math.degrees(math.atan2(e, n)) % 360.0))
errs = []
for tow, fixed, h in rows:
    if not fixed:
        continue
    t = const if ref is None else ref.get(round(tow * 1000))
    if t is None:
        continue
    errs.append(abs((h - t + 180.0) % 360.0 - 180.0))
n_all = n_input or len(rows)
if errs:
    s = sorted(errs)
    rms = math.sqrt(sum(x * x for x in errs) / len(errs))
    p95 = s[min(len(s) - 1, int(math.ceil(0.95 * len(s))) - 1)]
    print(f"{len(rows)} {len(errs)} {100.0 * len(errs) / max(n_all, 1):.1f} {rms:.3f} {p95:.3f} "
          f"{s[-1]:.3f} {sum(1 for x in errs if x > 1.0)}")
else:
    print(f"{len(rows)} 0 0.0 nan nan nan 0")
PY
}

# Runs a command RUNS times; sets T_S (median wall s), T_KB (peak RSS) and
# T_CPU (median user + system s).
timed() {  # label cmd...
  local label=$1
  shift
  python3 "$ROOT/benchmarks/timed_run.py" "$OUT/$label.time" "$RUNS" "$@" >"$OUT/$label.stdout" \
    2>"$OUT/$label.stderr" ||
    { echo "FAILED: $*" >&2; tail -n 5 "$OUT/$label.stderr" >&2; exit 1; }
  read -r T_S T_KB T_CPU <"$OUT/$label.time"
}

row() {  # label epochs seconds kb evaluation...   (uses T_CPU)
  local label=$1 epochs=$2 s=$3 kb=$4
  shift 4
  read -r _ fixed avail rms p95 _ gt1 <<<"$*"
  awk -v l="$label" -v n="$epochs" -v s="$s" -v kb="$kb" -v f="$fixed" -v a="$avail" -v r="$rms" \
      -v p="$p95" -v g="$gt1" -v c="$T_CPU" \
      'BEGIN{printf "%-34s %6d %8.3f %8.3f %8.3f %8.1f %7d %5.1f%% %7s %7s %7s\n",
      l, n, s, 1e3 * s / n, c, kb / 1024, f, a, r, p, g}'
}
ratio() {  # label rtk_s dh_s [rtk_cpu dh_cpu]
  awk -v l="$1" -v r="$2" -v d="$3" -v rc="${4:-0}" -v dc="${5:-0}" 'BEGIN{
    printf "  ratio RTKLIB/dualheading %-28s %6.2fx wall", l, r / d
    if (dc > 0) printf ", %6.2fx CPU", rc / dc
    printf "\n"}'
}

dh_solve() {  # label base rover length truth epochs_var extra-args...
  local label=$1 base=$2 rover=$3 length=$4 truth=$5
  shift 5
  timed "$label" "$DH" solve --base "$base" --rover "$rover" --nav "$NAV" \
    --baseline-length "$length" --output "$OUT/$label.csv" --quiet "$@"
  local ev
  ev=$(evaluate dh "$OUT/$label.csv" "$truth")
  EPOCHS=${ev%% *}
  DH_S=$T_S
  DH_CPU=$T_CPU
  row "$label" "$EPOCHS" "$T_S" "$T_KB" "$ev"
}
rtk_solve() {  # label base rover truth navsys freq armode baselen
  local label=$1 base=$2 rover=$3 truth=$4 conf
  conf=$(rtk_conf "$label" "$5" "$6" "$7" "$8")
  # First obs file = RTKLIB's rover = antenna 2, so the ENU baseline points 1 -> 2.
  timed "$label" rnx2rtkp -k "$conf" -o "$OUT/$label.pos" "$rover" "$base" "$NAV"
  local ev
  ev=$(evaluate rtk "$OUT/$label.pos" "$truth" "$EPOCHS")
  RTK_S=$T_S
  RTK_CPU=$T_CPU
  row "$label" "$EPOCHS" "$T_S" "$T_KB" "$ev"
}
# RTKLIB variants: continuous / instantaneous AR, without / with the length constraint.
rtk_variants() {  # prefix base rover truth navsys freq length dh_seconds
  local p=$1 base=$2 rover=$3 truth=$4 sys=$5 freq=$6 len=$7 dh_s=$8 v
  for v in cont:continuous:0 inst:instantaneous:0 cont_bl:continuous:$len inst_bl:instantaneous:$len; do
    IFS=: read -r name mode bl <<<"$v"
    rtk_solve "$p.rtklib_$name" "$base" "$rover" "$truth" "$sys" "$freq" "$mode" "$bl"
    ratio "$name" "$RTK_S" "$dh_s" "$RTK_CPU" "$DH_CPU"
  done
}

date -u '+# %Y-%m-%d %H:%M UTC'
echo "# $(uname -n), $(nproc) cores, $(dpkg-query -W -f='rtklib ${Version}' rtklib 2>/dev/null)"
echo "# dualheading: $DH"
echo "# columns: epochs = input epochs; fixed/avail = fixed epochs (RTKLIB Q=1); errors of fixed headings vs truth"
printf '%-34s %6s %8s %8s %8s %8s %7s %6s %7s %7s %7s\n' run epochs seconds ms/epoch cpu_s RSS_MB \
  fixed avail rms_deg p95_deg gt1deg

echo
echo "## (a) real pair $REAL ($REAL_LENGTH_M m, truth $REAL_HEADING_DEG deg), median of $REAL_RUNS runs"
RUNS=$REAL_RUNS
dh_solve real_gps_l1.dualheading "$REAL/base.obs" "$REAL/rover.obs" $REAL_LENGTH_M \
  $REAL_HEADING_DEG --systems G --frequencies single
rtk_variants real_gps_l1 "$REAL/base.obs" "$REAL/rover.obs" $REAL_HEADING_DEG 1 l1 \
  $REAL_LENGTH_M "$DH_S"
dh_solve real_all.dualheading "$REAL/base.obs" "$REAL/rover.obs" $REAL_LENGTH_M \
  $REAL_HEADING_DEG --systems GECJ --frequencies all
rtk_variants real_all "$REAL/base.obs" "$REAL/rover.obs" $REAL_HEADING_DEG 57 l1+2+3 \
  $REAL_LENGTH_M "$DH_S"

RUNS=1

# A static scenario at the real pair's place and time (ephemerides of base.nav).
scenario() {  # file duration_s rate_hz length_m
  cat >"$1" <<EOF
{
  "description": "benchmark: static $4 m, multi-GNSS (G E C J, 3 bands), $3 Hz, $2 s",
  "platform": {"lat_deg": 35.1347, "lon_deg": 136.9776, "height_m": 105.0, "baseline_length_m": $4},
  "motion": {"kind": "static", "heading_deg": 193.0, "pitch_deg": 0.5},
  "time": {"start": "2024-06-24 08:20:00", "duration_s": $2, "rate_hz": $3},
  "noise": {"phase_sigma_m": 0.003, "code_sigma_m": 0.5, "doppler_sigma_hz": 0.05,
            "multipath_phase_sigma_m": 0.001, "multipath_correlation_s": 30},
  "elevation_mask_deg": 10,
  "seed": 11
}
EOF
}

if [[ $LONG_DURATION_S != 0 ]]; then
  echo
  echo "## (b) simulated 10 Hz pair, $LONG_DURATION_S s, 1 m static"
  S=$OUT/sim_long
  scenario "$OUT/sim_long.json" "$LONG_DURATION_S" 10 1.0
  timed sim_long.simulate "$DH" simulate --nav "$NAV" --scenario "$OUT/sim_long.json" --out-dir "$S"
  echo "  simulated in $T_S s; $(du -m "$S/base.obs" | cut -f1) MB per RINEX file"
  dh_solve long_gps_l1.dualheading "$S/base.obs" "$S/rover.obs" 1.0 "$S/truth.csv" \
    --systems G --frequencies single
  for v in cont:continuous:0 inst_bl:instantaneous:1.0; do
    IFS=: read -r name mode bl <<<"$v"
    rtk_solve "long_gps_l1.rtklib_$name" "$S/base.obs" "$S/rover.obs" "$S/truth.csv" 1 l1 "$mode" "$bl"
    ratio "$name" "$RTK_S" "$DH_S" "$RTK_CPU" "$DH_CPU"
  done
  dh_solve long_all.dualheading "$S/base.obs" "$S/rover.obs" 1.0 "$S/truth.csv" --systems GECJ
  for v in cont:continuous:0 inst_bl:instantaneous:1.0; do
    IFS=: read -r name mode bl <<<"$v"
    rtk_solve "long_all.rtklib_$name" "$S/base.obs" "$S/rover.obs" "$S/truth.csv" 57 l1+2+3 "$mode" "$bl"
    ratio "$name" "$RTK_S" "$DH_S" "$RTK_CPU" "$DH_CPU"
  done
  rm -rf "$S"
fi

if [[ ${SKIP_GROWTH:-0} != 1 ]]; then
  echo
  echo "## (c1) dualheading time per epoch vs signals, real pair, median of $REAL_RUNS runs"
  RUNS=$REAL_RUNS
  for v in "G single" "G all" "GECJ single" "GECJ all"; do
    read -r sys freq <<<"$v"
    dh_solve "real_${sys}_$freq.dualheading" "$REAL/base.obs" "$REAL/rover.obs" $REAL_LENGTH_M \
      $REAL_HEADING_DEG --systems "$sys" --frequencies "$freq"
  done
  RUNS=1
  echo
  echo "## (c2) dualheading time per epoch vs baseline length, simulated 30 s at 10 Hz, G E C J"
  for len in 0.5 1.0 2.0; do
    S=$OUT/sim_len_$len
    scenario "$S.json" 30 10 "$len"
    timed "sim_len_$len.simulate" "$DH" simulate --nav "$NAV" --scenario "$S.json" --out-dir "$S"
    dh_solve "len_${len}_gps_l1.dualheading" "$S/base.obs" "$S/rover.obs" "$len" "$S/truth.csv" \
      --systems G --frequencies single
    dh_solve "len_${len}_all.dualheading" "$S/base.obs" "$S/rover.obs" "$len" "$S/truth.csv" \
      --systems GECJ
    rm -rf "$S"
  done
fi

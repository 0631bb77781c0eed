#!/usr/bin/env bash
# Set-up, build, then the main job on the bundled real two-receiver log:
# heading of every epoch of the Septentrio 1 m pair (reference 193.028 deg).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh dualheading dualheading-plot
d=data/real/septentrio_static_1m
mkdir -p build/demo
echo "== dualheading info (the two logs) =="
build/bin/dualheading info "$d/base.obs" "$d/rover.obs"
echo
echo "== dualheading solve (all systems and frequencies) =="
build/bin/dualheading solve --base "$d/base.obs" --rover "$d/rover.obs" --nav "$d/base.nav" \
  --baseline-length 0.9902 --output build/demo/heading.csv
echo "first epochs of build/demo/heading.csv:"
head -4 build/demo/heading.csv
build/bin/dualheading plot heading --input build/demo/heading.csv --output build/demo/heading.png && echo "heading plot: build/demo/heading.png"

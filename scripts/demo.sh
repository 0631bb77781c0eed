#!/usr/bin/env bash
# Set-up, build, then the main job on the bundled real two-receiver log.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
d=data/real/septentrio_static_1m
build/bin/dualheading info "$d/base.obs" "$d/rover.obs"

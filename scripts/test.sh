#!/usr/bin/env bash
# Set-up, build, then the whole test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
ctest --test-dir build --output-on-failure -j2 --timeout 600

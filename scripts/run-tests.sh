#!/usr/bin/env bash
# Sets up (scripts/setup.sh) and runs every test with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
preset=${FABRIC_PRESET:-release}
ctest --preset "$preset" -j "$(nproc)" "$@"

#!/usr/bin/env bash
# Sets up (scripts/setup.sh) and runs the main job: for now a demo scene through fabric-sim.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p out
echo "demo: a 20 x 20 cm cloth hanging from its top edge (examples/hanging-cloth.json)"
build/bin/fabric-sim run examples/hanging-cloth.json --steps 2000 --output out/hanging-cloth-result.json
echo "demo: result written to out/hanging-cloth-result.json"

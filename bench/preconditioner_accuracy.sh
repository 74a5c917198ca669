#!/usr/bin/env bash
# Benchmark (not a test): the PCG's two preconditioners at the same tolerance, on the figure-8
# scene. Runs examples/figure8-press.json for 1200 steps (1.2 s) with SSOR and with block
# Jacobi at relative tolerance 1e-4 (no velocity floor), and with SSOR at 1e-10 as the
# reference; prints each run's step time and PCG iterations, and the rms vertex error of the
# two 1e-4 runs against the reference.
#
#   bench/preconditioner_accuracy.sh          (after building into build/)
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
cd "$(dirname "$0")/.."
out=$(mktemp -d)
python3 - "$out" <<'PY'
import json, sys
for p in ('ssor', 'block_jacobi'):
    for t in (1e-4, 1e-10):
        d = json.load(open('examples/figure8-press.json'))
        d['solver'].update(preconditioner=p, tolerance=t, max_iterations=2000, velocity_tolerance=0)
        json.dump(d, open(f'{sys.argv[1]}/{p}_{t:g}.json', 'w'))
PY
for run in ssor_0.0001 block_jacobi_0.0001 ssor_1e-10; do
  echo -n "$run: "
  build/bin/fabric-sim run "$out/$run.json" --steps 1200 --quiet --output "$out/$run.out.json" | grep 'step time'
done
python3 - "$out" <<'PY'
import json, math, sys
pos = lambda f: [c for v in json.load(open(f))['positions'] for c in v]
ref = pos(f'{sys.argv[1]}/ssor_1e-10.out.json')
for p in ('ssor', 'block_jacobi'):
    x = pos(f'{sys.argv[1]}/{p}_0.0001.out.json')
    print(f'{p} at 1e-4: rms vertex error against ssor at 1e-10: '
          f'{math.sqrt(sum((a - b) ** 2 for a, b in zip(x, ref)) / (len(x) / 3)):.3g} m')
PY
rm -r "$out"

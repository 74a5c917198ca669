#!/usr/bin/env bash
# Benchmark (not a test): the SSOR relaxation factor against the mesh size, on the figure-8
# scene (examples/figure8-press.json, tolerance 1e-3) at 16², 32², 64² and 128² vertices. For
# each size and each ω of OMEGAS it prints the PCG iterations a step (mean, median, max) and
# the rms and largest vertex distance, after the run, from a 1e-10 solve with the default ω:
# the measurements behind sim::DefaultSsorOmega. Steps: 2000 at 16² and 32², 800 at 64², 300
# at 128² (about 4 minutes in all on the 2-core VM).
#
#   bench/ssor_omega_sweep.sh [OMEGAS...]    (default: 1.1 1.2 1.3 1.4 1.5 1.6 1.7 1.8 1.9;
#                                            after building into build/)
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
cd "$(dirname "$0")/.."
omegas=("$@")
[ ${#omegas[@]} -gt 0 ] || omegas=(1.1 1.2 1.3 1.4 1.5 1.6 1.7 1.8 1.9)
out=$(mktemp -d)
trap 'rm -r "$out"' EXIT
scene() {  # SIZE OMEGA TOLERANCE FILE (OMEGA 0: the default; a tolerance below 1e-6 lifts the
           # iteration cap and the velocity floor)
  local settings=(--solver "tolerance=$3")
  [ "$(python3 -c "print($3 < 1e-6)")" = True ] && settings+=(--solver max_iterations=5000 --solver velocity_tolerance=0)
  [ "$2" != 0 ] && settings+=(--solver "ssor_omega=$2")
  bench/scene_variant.py examples/figure8-press.json "$4" --resolution "$1" "${settings[@]}"
}
echo "size  omega  iterations mean / median / max  rms / max distance from the 1e-10 solve (m)"
for n in 16 32 64 128; do
  steps=2000
  [ "$n" -eq 64 ] && steps=800
  [ "$n" -eq 128 ] && steps=300
  scene "$n" 0 1e-10 "$out/ref.json"
  build/bin/fabric-sim run "$out/ref.json" --steps "$steps" --quiet --output "$out/ref.out.json" >/dev/null
  for w in "${omegas[@]}"; do
    scene "$n" "$w" 1e-3 "$out/run.json"
    build/bin/fabric-sim run "$out/run.json" --steps "$steps" --quiet --output "$out/run.out.json" >/dev/null
    python3 - "$n" "$w" "$out" <<'PY'
import json, math, sys
n, w, out = sys.argv[1:]
ref = json.load(open(f'{out}/ref.out.json'))['positions']
run = json.load(open(f'{out}/run.out.json'))
d = [math.dist(a, b) for a, b in zip(run['positions'], ref)]
p = run['pcg']
print(f"{n:>4}²  {float(w):4.2f}   {p['iterations_mean']:6.2f} / {p['iterations_median']:4.0f} / {p['iterations_max']:4.0f}"
      f"        {math.sqrt(sum(x * x for x in d) / len(d)):.2e} / {max(d):.2e}")
PY
  done
done

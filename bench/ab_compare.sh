#!/usr/bin/env bash
# Benchmark (not a test): two builds of fabric-bench against each other on the figure-8 scene,
# the way bench/README.md says to compare them on a shared machine whose speed drifts: their
# `scaling` runs alternated (base, new, base, new, ...), so that both see the same hours. Prints
# each round's step median, p99.9, PCG median and PCG iterations a step, then for each build the
# lowest and the median of those figures over the rounds, and new's medians over base's.
#
#   bench/ab_compare.sh BASE NEW [--size N] [--threads 1|2] [--rounds R] [--steps S]
#
# BASE, NEW: fabric-bench binaries (copy the base one aside before rebuilding, e.g.
# cp build/bin/fabric-bench /tmp/fabric-bench-base). Defaults: --size 32, --threads 1,
# --rounds 5, --steps 1500 (the timed steps of each run; fabric-bench scaling --steps).
set -euo pipefail
usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  usage
  exit 0
fi
if [ $# -lt 2 ]; then
  usage >&2
  exit 2
fi
base=$1 new=$2
shift 2
size=32 threads=1 rounds=5 steps=1500
while [ $# -gt 0 ]; do
  [ $# -ge 2 ] || { echo "ab_compare.sh: $1 needs a value (see --help)" >&2; exit 2; }
  case "$1" in
    --size) size=$2 ;;
    --threads) threads=$2 ;;
    --rounds) rounds=$2 ;;
    --steps) steps=$2 ;;
    *) echo "ab_compare.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift 2
done
for bin in "$base" "$new"; do
  [ -x "$bin" ] || { echo "ab_compare.sh: $bin is not an executable" >&2; exit 2; }
done
out=$(mktemp -d)
trap 'rm -r "$out"' EXIT
echo "figure-8 scene, ${size}², $threads thread(s), $steps timed steps a run, $rounds rounds"
echo "round build  median_us  p999_us  pcg_median_us  iterations"
for r in $(seq "$rounds"); do
  for which in base new; do
    bin=$base
    [ "$which" = new ] && bin=$new
    "$bin" scaling --size "$size" --threads "$threads" --steps "$steps" --out "$out/$which" >/dev/null 2>&1 ||
      { echo "ab_compare.sh: $bin scaling failed" >&2; exit 1; }
    python3 - "$r" "$which" "$out/$which/scaling.csv" <<'PY' | tee -a "$out/rounds.txt"
import csv, sys
r, which, path = sys.argv[1:]
row = list(csv.DictReader(open(path)))[0]
print(f"{r:>5} {which:<5} {float(row['median_us']):>10.1f} {float(row['p999_us']):>8.1f}"
      f" {float(row['pcg_median_us']):>14.1f} {float(row['pcg_iterations_mean']):>11.3f}")
PY
  done
done
python3 - "$out/rounds.txt" <<'PY'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    _, which, *values = line.split()
    runs.setdefault(which, []).append([float(v) for v in values])
names = ["median_us", "p999_us", "pcg_median_us", "iterations"]
medians = {}
print("\nbuild  figure          lowest   median")
for which in ("base", "new"):
    for k, name in enumerate(names):
        column = [run[k] for run in runs[which]]
        medians[(which, name)] = statistics.median(column)
        print(f"{which:<5}  {name:<14} {min(column):>7.1f} {medians[(which, name)]:>8.1f}")
print("\nnew / base (medians): " +
      ", ".join(f"{name} {medians[('new', name)] / medians[('base', name)]:.3f}" for name in names))
PY

#!/usr/bin/env bash
# Runs every fabric-bench mode and regenerates docs/performance.md from their results
# (CSV, SVG and a Markdown fragment per mode in docs/perf/).
#
#   bench/run_all.sh            the real run (about 6 minutes on the 2-core VM), into docs/
#   bench/run_all.sh --quick    a smoke run of every mode, into bench-out/quick/
#
# Environment: PEERS_SRC (default ../shared/peers) holds the peer programs; the peers need
# libbullet-dev and libmujoco-dev, which this script installs with apt-get when it can (the
# main build does not need them). Without them the peers mode says so and skips those peers.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=""
base=docs
if [ "${1:-}" = "--quick" ]; then
  quick="--quick"
  base=bench-out/quick
fi
out=$base/perf
doc=$base/performance.md
peers_src=${PEERS_SRC:-../shared/peers}

# peer packages, only for the peers mode
missing=()
for pkg in libbullet-dev libmujoco-dev; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  echo "run_all: installing ${missing[*]} for the peers mode"
  if ! { $sudo_cmd apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq \
      --no-install-recommends "${missing[@]}"; }; then
    echo "run_all: could not install ${missing[*]}; the peers mode will report them as missing"
  fi
fi

# a release build (warnings are not errors here: this is a measurement, not CI)
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target fabric-bench
bin=build/bin/fabric-bench

mkdir -p "$out"
rm -f "$out"/*.md
# one mode at a time, so that no two benchmarks share the cores; a failing mode is reported in
# the document (its section says so) and the others still run
failed=""
run_mode() {
  local mode=$1
  shift
  local rc=0
  $bin "$mode" $quick --out "$out" "$@" || rc=$?
  # stability's exit code 3 means a non-finite number escaped: its report says where
  if [ $rc -ne 0 ] && ! { [ "$mode" = stability ] && [ $rc -eq 3 ]; }; then
    echo "run_all: $mode failed (exit code $rc)"
    failed="$failed $mode"
    rm -f "$out/$mode.md"
  fi
}
run_mode scaling
# the two-thread step at every size (the issue's both-cores target is 64²), in its own folder
$bin scaling $quick --threads 2 --out "$out/threads2" || echo "run_all: two-thread scaling failed"
# the 32² step under the real-time cap on the PCG's iterations (what the cap costs the finger
# force is the accuracy mode's stroke case)
rt_cap=16
$bin scaling $quick --size 32 --max-iterations $rt_cap --out "$out/cap$rt_cap" ||
  echo "run_all: capped scaling failed"
run_mode trimming
run_mode peers --peers-src "$peers_src"
run_mode accuracy
run_mode stability
# every stability cell again on the two-thread step
$bin stability $quick --threads 2 --out "$out/threads2" || echo "run_all: two-thread stability failed"
run_mode work
# the cost of a PCG iteration, of the solve's fixed part and of the preconditioner's build at the
# targets' sizes with warm caches, beside the scaling runs' own line in the room each target
# leaves for iterations (room() below); size:threads:rounds
room_runs="32:1:30 64:2:15 128:1:6 128:2:6"
[ -n "$quick" ] && room_runs="32:1:5"
for r in $room_runs; do
  IFS=: read -r n t rounds <<< "$r"
  $bin solve --size "$n" --threads "$t" --steps "$rounds" --out "$out/solve/${n}x$t" > /dev/null ||
    echo "run_all: solve at ${n}² on $t thread(s) failed"
done

# instructions per step inside sim::Step, counted by callgrind (this VM has no hardware counters)
cg_steps=20
if command -v valgrind > /dev/null; then
  sizes="16 32"
  [ -n "$quick" ] && sizes="16"
  {
    printf '%s\n' "Instructions per step, counted by callgrind inside \`sim::Step\` only (client requests around" \
      "the $cg_steps counted steps: \`valgrind --tool=callgrind --collect-atstart=no $bin work --size N --steps $cg_steps\`;" \
      "valgrind's processor has no AVX-512, so where the build has the eight-lane membrane kernels these are the" \
      "counts of the four-lane path, which gives the same results):"
    echo
    echo "| vertices | instructions per step |"
    echo "|---|---|"
  } > "$out/work_callgrind.md"
  echo "n,steps,instructions_per_step" > "$out/work_callgrind.csv"
  scratch=$(mktemp -d)
  for n in $sizes; do
    cg=$scratch/callgrind.out
    # a failed count (valgrind cannot decode an instruction, say) is reported in the table, and
    # the rest of the report is still written
    valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$cg" \
      $bin work --size "$n" --steps $cg_steps --no-progress --out "$scratch" > /dev/null 2>&1 || true
    ir=$(awk '/^summary:/ {print $2}' "$cg" 2> /dev/null || true)
    rm -f "$cg"
    if [ -z "$ir" ] || [ "$ir" = 0 ]; then
      echo "$n,$cg_steps,nan" >> "$out/work_callgrind.csv"
      echo "| ${n}² | callgrind run failed |" >> "$out/work_callgrind.md"
      continue
    fi
    per_step=$(awk -v ir="$ir" -v s=$cg_steps 'BEGIN {printf "%.0f", ir / s}')
    echo "$n,$cg_steps,$per_step" >> "$out/work_callgrind.csv"
    echo "| ${n}² | $(awk -v x="$per_step" 'BEGIN {printf "%.2f M", x / 1e6}') |" >> "$out/work_callgrind.md"
  done
  cat "$out/work_callgrind.md" >> "$out/work.md"
  rm -r "$out/work_callgrind.md" "$scratch"
else
  echo "valgrind is not installed: instruction counts not measured." >> "$out/work.md"
fi

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')
simd=$(grep -m1 '^flags' /proc/cpuinfo | tr ' ' '\n' | grep -xE 'avx2|fma|avx512f' | tr '\n' ' ')
cache=$(grep -m1 'cache size' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')

# the issue's targets, read from this run's CSVs (nothing typed in by hand)
targets() {
  local sc=$out/scaling.csv pe=$out/peers.csv
  echo "| target (issue 5) | measured in this run | met |"
  echo "|---|---|---|"
  if [ -f "$sc" ]; then
    awk -F, 'NR > 1 && $1 == 32 {
      printf "| figure-8 scene 32², median step <= 250 µs (one core) | %.0f µs | %s |\n", $6, ($6 <= 250 ? "yes" : "no")
      printf "| figure-8 scene 32², p99.9 <= 600 µs | %.0f µs | %s |\n", $8, ($8 <= 600 ? "yes" : "no") }
      NR > 1 && $1 == 128 {
      printf "| 128² at 250 Hz or better (median step <= 4 ms) | %.2f ms (%.0f Hz) | %s |\n", $6 / 1000, 1e6 / $6, ($6 <= 4000 ? "yes" : "no") }' "$sc"
  fi
  if [ -f "$pe" ]; then
    awk -F, 'NR > 1 && $1 == "Bullet impl-cg (float)" && $4 == "yes" {
      printf "| >= 20x faster per step than Bullet impl-cg at N = %s (hang scene) | %.1fx | %s |\n", $2, $10, ($10 >= 20 ? "yes" : "no") }' "$pe"
  fi
  local capped=$out/cap$rt_cap/scaling.csv ac=$out/accuracy.csv
  if [ -f "$capped" ]; then
    # the finger force's error under the cap and without it, from this run's stroke sweep
    local errors="see the accuracy section"
    [ -f "$ac" ] && errors=$(awk -F, -v cap=$rt_cap 'NR > 1 && $1 == "stroke" && $5 == 0.001 {
        if ($2 == "cap" && $6 == cap) c = $19; if ($2 == "tolerance") u = $19 }
        END { if (c != "" && u != "") printf "RMS finger force error %.1e of the RMS force against %.1e uncapped", c, u;
              else printf "see the accuracy section" }' "$ac")
    awk -F, -v cap=$rt_cap -v errors="$errors" 'NR > 1 && $1 == 32 {
      printf "| figure-8 scene 32², the PCG capped at %d iterations a step (%s; [cap%d/](perf/cap%d/)): median <= 250 µs | %.0f µs (%d steps at the cap) | %s |\n", cap, errors, cap, cap, $6, $18, ($6 <= 250 ? "yes" : "no")
      printf "| the same, p99.9 <= 600 µs | %.0f µs | %s |\n", $8, ($8 <= 600 ? "yes" : "no") }' "$capped"
  fi
  local t2=$out/threads2/scaling.csv
  if [ -f "$t2" ]; then
    awk -F, 'NR > 1 && $1 == 64 {
      printf "| 64² at 1 kHz on both cores (p99.9 < 1 ms) | two threads: median %.2f ms, p99.9 %.2f ms a step ([threads2/](perf/threads2/)); the 60 s haptic loop at 64², run by hand (`bench/client/haptic_loop_bench.sh 60 circle 20 2 64`): [haptic-client.md](haptic-client.md#measured-benchmark-not-a-test) | %s |\n", $6 / 1000, $8 / 1000, ($8 < 1000 ? "step fits" : "no") }
      NR > 1 && $1 == 128 {
      printf "| 128² at 250 Hz or better, two threads | %.2f ms (%.0f Hz) | %s |\n", $6 / 1000, 1e6 / $6, ($6 <= 4000 ? "yes" : "no") }' "$t2"
  fi
  echo "| memory per vertex and flops per step against the paper's model, with instruction counts | see the last section | reported |"
}
# How many PCG iterations fit in each target's step time: the budget less the step's other
# work, over one iteration, both from the scaling runs' line of the step's time against its
# iterations; beside them the same from parts (the split's update and rest, fabric-bench
# solve's warm minimums of the preconditioner's build, the fixed part and the iteration)
room() {
  echo "| target | threads | step time | the step's work besides the iterations, in the step (from parts) | one iteration, in the step (warm) | iterations that fit | the step's iterations, median / p99.9 |"
  echo "|---|---|---|---|---|---|---|"
  local r n t rounds budget name sc so
  for r in $room_runs; do
    IFS=: read -r n t rounds <<< "$r"
    case $n in
      32) budget=250 name="32², the median step";;
      64) budget=1000 name="64² at 1 kHz (the p99.9 step)";;
      128) budget=4000 name="128² at 250 Hz (the median step)";;
      *) continue;;  # a size with no target
    esac
    sc=$out/scaling.csv
    [ "$t" = 2 ] && sc=$out/threads2/scaling.csv
    so=$out/solve/${n}x$t/solve.csv
    [ -f "$sc" ] && [ -f "$so" ] || continue
    awk -F, -v n="$n" -v t="$t" -v budget="$budget" -v name="$name" '
      FNR == 1 { file++ }
      file == 1 && FNR > 1 && $1 == n { parts = $13 + $15; iterations = sprintf("%d / %.0f", $16, $25); other = $23; iteration = $24 }
      file == 2 && FNR > 1 { warm_iteration = $8; parts += $10 + $12 }
      END {
        if (iterations == "") exit
        if (iteration == "" || iteration <= 0) {
          printf "| %s | %d | %d µs | not fitted (%.0f µs) | not fitted (%.1f µs) | | %s |\n", name, t, budget, parts, warm_iteration, iterations
          exit
        }
        fit = (budget - other) / iteration
        printf "| %s | %d | %d µs | %.0f µs (%.0f µs) | %.1f µs (%.1f µs) | %.1f | %s |\n", name, t, budget, other, parts, iteration, warm_iteration, (fit > 0 ? fit : 0), iterations }' "$sc" "$so"
  done
}
mem=$(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)
{
  echo "# Performance, accuracy and stability of the fabrichand solver"
  echo
  echo "Regenerated by \`bench/run_all.sh\` (every figure below states the \`fabric-bench\` command that"
  echo "produced it; binaries from the \`release\` preset, \`build/bin/fabric-bench\`)."
  echo
  echo "- Machine: $cpu, $(nproc) online cores (\`nproc\`), $mem memory, cache $cache, SIMD: $simd; $(uname -sr)"
  echo "- Compiler: $(c++ --version | head -1); flags: $(grep -E '^CMAKE_CXX_FLAGS_RELEASE:' build/CMakeCache.txt | cut -d= -f2-); FABRIC_ARCH: $(grep -E '^FABRIC_ARCH:' build/CMakeCache.txt | cut -d= -f2-) (-march, with -mno-avx512f); eight-lane AVX-512 membrane kernels: $(grep -qE '^FABRIC_TARGET_AVX512:[A-Z]*=1$' build/CMakeCache.txt && echo yes || echo no)"
  echo "- Commit: $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- sim bench || echo ' (with local changes)')"
  echo "- Date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "- Load average at the end of the run: $(cut -d' ' -f1-3 /proc/loadavg) (the machine is shared: tails are noisy)"
  echo "- Results: [\`perf/\`](perf/) (CSV per mode, SVG per figure); how they are measured: [bench/README.md](../bench/README.md)"
  echo
  echo "## Against the targets of issue 5"
  echo
  targets
  echo
  echo "Where the figures and the misses come from, measured and written up in [architecture-notes.md](architecture-notes.md) (the rows on the SSOR preconditioner, on its single-precision sweeps and on the PCG's start): a one-thread solve at the timing scenes' tolerance runs the SSOR sweeps in floats, a vertex and its partner in one AVX register, which took the 32² step's median 6 % and its p99.9 17 % below the double sweeps' in the same hour (eight alternated rounds on 21-12-2026) (alternated runs, \`--double-sweeps\`); this machine's speed drifts 10-20 % from hour to hour, so a single run's figures near a target can fall on either side of it (\`bench/ab_compare.sh\` compares two builds within the hour). The 32² tail is the few steps after each contact event (the fingertip catching or letting go of a vertex), which take 20-28 PCG iterations from a start a third to half as poor as none, and no start correction tried removes them (local, coarse and recycled-Krylov starts, each solved exactly); at 64² and 128² the step is the PCG's iteration count, which a smoothed-aggregation V-cycle halves at every size, at 2.4-2.5 times an SSOR iteration's cost (timed on a probe). A real-time cap on the PCG's iterations bounds that tail instead (the rows at a cap of 16: \`fabric-bench scaling --size 32 --max-iterations 16\`): the steps it stops early are the tail's, what that costs the finger force is the accuracy section's stroke case (its cap sweep), and the median step, which takes 6 iterations, stays as it is. The room the targets leave for PCG iterations is the table below, and why no preconditioner probed here fits it at 64² and 128² is in [architecture-notes.md](architecture-notes.md#the-two-grids-coarse-update-and-the-room-the-targets-leave)."
  echo
  echo "How many PCG iterations each target's step time leaves room for, once the step's other work is done. Both figures come from the scaling runs below, inside the real step: the line through each timed step's time against its PCG iterations, over the steps that solved once (each count's median a point; the scaling table's column and [scaling_iterations.svg](perf/scaling_iterations.svg)), whose intercept is the work besides the iterations and whose slope is one iteration. In brackets, the same from parts: the split's median update and rest plus \`fabric-bench solve --size N --threads T\`'s minimums of the preconditioner's build and the solve's fixed part, and that mode's iteration ([solve/](perf/solve/)), a system built and solved again and again with warm caches:"
  echo
  room
  echo
  echo "The 64² target is on its p99.9 step, whose iterations are the contact events' (the fingertip catching or letting go of vertices), well above the median's."
  echo
  for mode in scaling trimming peers accuracy stability work; do
    case $mode in
      scaling) title="Scaling: step time against size (the paper's figure 9)";;
      trimming) title="Scene trimming: a scene pays only for the terms it uses";;
      peers) title="Peers: Bullet and MuJoCo on the same scene";;
      accuracy) title="Accuracy: error against run time";;
      stability) title="Stability on stiff and extreme cases";;
      work) title="Memory and work per step against the paper's cost model";;
    esac
    echo "## $title"
    echo
    if [ -f "$out/$mode.md" ]; then cat "$out/$mode.md"; else echo "(no results: the mode failed in this run)"; fi
    echo
    if [ "$mode" = stability ] && [ -f "$out/threads2/stability.md" ]; then
      echo "### Two threads"
      echo
      echo "The same cells on the two-thread step (\`fabric-bench stability --threads 2\`, [threads2/stability.md](perf/threads2/stability.md)):"
      echo
      grep -E '^- [a-z ]+: [0-9]+ cells$' "$out/threads2/stability.md"
      echo
      grep -E 'non-finite number' "$out/threads2/stability.md" | head -1
      echo
    fi
    if [ "$mode" = scaling ] && [ -f "$out/threads2/scaling.md" ]; then
      echo "### Two threads"
      echo
      sed 's|(perf/|(perf/threads2/|g' "$out/threads2/scaling.md"
      echo
    fi
  done
} > "$doc"
echo "run_all: wrote $doc"
if [ -n "$failed" ]; then
  echo "run_all: failed modes:$failed"
  exit 1
fi

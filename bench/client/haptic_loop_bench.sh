#!/usr/bin/env bash
# Benchmark (not a test) of the 1 kHz haptic loop on the paper's figure-8 scene: fabric-client
# against fabric-device-emulator over UDP on 127.0.0.1 for DURATION seconds (default 60),
# the emulator playing SCRIPT (default circle, the paper's psychometric exploration), the solver
# capped at ITERATIONS PCG iterations a solve (default 20; 0 keeps the scene's 100), the step
# on THREADS solver threads (default 1; 2 sweeps the two halves of the cloth at once), the
# cloth at RESOLUTION x RESOLUTION vertices (default 32, the scene's own; 64 is issue 5's
# both-cores target). Prints the achieved rate, step-time percentiles, deadline misses, period
# jitter and the device-to-force latency, and the machine they were measured on; while it runs,
# fabric-client's progress line every 10 s.
#
#   bench/client/haptic_loop_bench.sh [DURATION] [SCRIPT] [ITERATIONS] [THREADS] [RESOLUTION]
#   (after building into build/)
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
cd "$(dirname "$0")/../.."
duration=${1:-60}
script=${2:-circle}
iterations=${3:-20}
threads=${4:-1}
resolution=${5:-32}
bin=build/bin
out=$(mktemp -d)
scene=examples/figure8-press.json
if [ "$resolution" != 32 ]; then
  scene=$out/figure8-press-$resolution.json
  bench/scene_variant.py examples/figure8-press.json "$scene" --resolution "$resolution"
fi
port=$((20000 + RANDOM % 20000))

"$bin/fabric-device-emulator" --port "$port" --script "$script" --duration "$((duration + 2))" \
  --record "$out/device.json" --record-every 100 > "$out/device.out" &
emulator=$!
sleep 0.3
"$bin/fabric-client" haptic --scene "$scene" --device "udp://127.0.0.1:$port" \
  --duration "$duration" --record "$out/session.json" --record-every 100 --max-iterations "$iterations" \
  --solver-threads "$threads" --progress-every 10 > /dev/null
wait "$emulator"

python3 - "$out/session.json" "$out/device.json" "$threads" <<'PY'
import json, os, platform, subprocess, sys
s = json.load(open(sys.argv[1]))
d = json.load(open(sys.argv[2]))
m = s["summary"]
def pct(p):
    return f'median {p["median"]:.0f}  p99 {p["p99"]:.0f}  p99.9 {p["p999"]:.0f}  max {p["max"]:.0f} µs'
cpu = "?"
try:
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip(); break
except OSError:
    pass
print(f"machine: {platform.node()} {platform.system()} {platform.release()}, {os.cpu_count()} cores ({cpu})")
print(f"scene: {s['scene']} ({s['vertices']} vertices), {s['duration_s']} s, script {d['script']}, solver threads {sys.argv[3]}")
print(f"achieved rate: {m['achieved_rate_hz']:.1f} Hz ({m['ticks']} periods in {m['wall_s']:.2f} s)")
print(f"deadline misses: {m['deadline_misses']} ({100.0 * m['deadline_misses'] / max(m['ticks'], 1):.1f} % of periods), "
      f"skipped periods: {m['skipped_periods']}")
print(f"solver step:      {pct(m['step_time_us'])}")
print(f"period work:      {pct(m['tick_time_us'])}")
print(f"wake-up jitter:   {pct(m['wake_jitter_us'])}")
print(f"receive to send:  {pct(m['receive_to_send_us'])}")
print(f"device to force:  {pct(d['device_to_force_latency_us'])}  (emulator: now - echoed timestamp)")
print(f"not converged steps: {m['not_converged_steps']}, rejected: {m['rejected_steps']}, watchdog trips: {m['watchdog_trips']}, "
      f"max force sent {m['max_force_sent_n']:.3f} N")
print(f"link: {m['link']['accepted']} accepted, {m['link']['dropped']} dropped")
PY
rm -rf "$out"

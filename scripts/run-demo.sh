#!/usr/bin/env bash
# Sets up (scripts/setup.sh) and runs the main job:
#   1. fabric-server on loopback with its embedded SQLite catalogue, created and seeded with the
#      published fabrics on first run (out/demo-catalog.db), and a look at what it serves;
#   2. a headless haptic session: fabric-client's 1 kHz loop on the paper's figure-8 scene
#      against fabric-device-emulator over UDP on 127.0.0.1, recorded to out/;
#   3. the same scene through fabric-sim on a draped cloth, for the solver's own figures.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p out
bin=build/bin

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
free_udp_port() { python3 -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

echo "== 1. catalogue server"
port=$(free_port)
$bin/fabric-server --db out/demo-catalog.db --listen "127.0.0.1:$port" > out/demo-server.log 2>&1 &
server=$!
trap 'kill $server 2> /dev/null || true; wait $server 2> /dev/null || true' EXIT
python3 - "$port" <<'PY'
import json, sys, time, urllib.request
base = f"http://127.0.0.1:{sys.argv[1]}"
for _ in range(100):
    try:
        urllib.request.urlopen(base + "/healthz", timeout=1).read()
        break
    except OSError:
        time.sleep(0.1)
else:
    sys.exit("demo: fabric-server did not come up (see out/demo-server.log)")
page = json.load(urllib.request.urlopen(base + "/api/v1/fabrics?limit=100"))
items = page.get("items", page if isinstance(page, list) else [])
print(f"serving {base}: {len(items)} fabrics in the catalogue, for example:")
for f in items[:5]:
    print("  -", f.get("name"), "|", f.get("composition") or f.get("fibre_weave") or "")
print(f"  portfolio: {base}/   API: {base}/api/v1/openapi.json")
PY

echo "== 2. headless haptic session (client + device emulator over UDP, 3 s)"
udp=$(free_udp_port)
$bin/fabric-device-emulator --port "$udp" --script press --duration 4 --record out/demo-emulator.json > out/demo-emulator.log 2>&1 &
emulator=$!
$bin/fabric-client haptic --scene examples/figure8-press.json --device "udp://127.0.0.1:$udp" --duration 3 \
  --record out/demo-session.json --progress-every 1 > out/demo-session-summary.json
wait $emulator || true
python3 - <<'PY'
import json
s = json.load(open("out/demo-session-summary.json"))
st, lat = s["step_time_us"], s["receive_to_send_us"]
print(f"loop: {s['ticks']} periods, achieved {s['achieved_rate_hz']:.0f} Hz, {s['deadline_misses']} deadline misses")
print(f"solver step: median {st['median']:.0f} us, p99 {st['p99']:.0f} us, p99.9 {st['p999']:.0f} us")
print(f"device-to-force latency: median {lat['median']:.0f} us, p99 {lat['p99']:.0f} us")
print(f"largest force sent {s['max_force_sent_n']:.4f} N; watchdog trips {s['watchdog_trips']}; "
      f"rejected steps {s['rejected_steps']}; packets accepted {s['link']['accepted']} of {s['link']['received']}")
PY
echo "session record: out/demo-session.json"

echo "== 3. fabric-sim on the draped figure-8 cloth (2 s of pressing and stroking)"
$bin/fabric-sim run examples/figure8-press.json --settle --steps 2000 --quiet --output out/figure8-result.json
echo "demo done: results in out/"

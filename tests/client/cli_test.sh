#!/usr/bin/env bash
# The two programs as a user runs them: --help documents every option, bad input fails with
# exit status 2 and a message, and a 2 s emulator + client session over UDP writes records that
# parse. Usage: cli_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_usage_error() {  # expect_usage_error "message fragment" command...
  local fragment=$1; shift
  "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$* exited $rc, expected 2"
  grep -q -- "$fragment" "$tmp/err" || fail "$*: stderr lacks '$fragment': $(cat "$tmp/err")"
}

# help
"$bin/fabric-client" haptic --help > "$tmp/help" || fail "fabric-client haptic --help"
for o in scene device duration record record-every stiffness damping proxy-mass device-damping \
         max-force max-rate watchdog-ms ramp-ms tactile-pitch-mm finger-radius-mm workspace-offset max-iterations \
         solver-threads progress-every quiet; do
  grep -q -- "--$o" "$tmp/help" || fail "fabric-client help lacks --$o"
done
"$bin/fabric-device-emulator" --help > "$tmp/help" || fail "fabric-device-emulator --help"
for o in port bind script duration record origin depth-mm travel-mm loss delay-ms duplicate reorder \
         corrupt seed silent-after silent-for hand-mass hand-stiffness hand-damping; do
  grep -q -- "--$o" "$tmp/help" || fail "emulator help lacks --$o"
done

# bad input
scene="$src/examples/figure8-press.json"
expect_usage_error "unknown command" "$bin/fabric-client" fly
expect_usage_error "--device is required" "$bin/fabric-client" haptic --scene "$scene" --duration 1
expect_usage_error "udp://HOST:PORT" "$bin/fabric-client" haptic --scene "$scene" --device tcp://x:1 --duration 1
expect_usage_error "port must be 1..65535" "$bin/fabric-client" haptic --scene "$scene" --device udp://127.0.0.1:70000 --duration 1
expect_usage_error "not a finite number" "$bin/fabric-client" haptic --scene "$scene" --device udp://127.0.0.1:9 --duration soon
expect_usage_error "not passive" "$bin/fabric-client" haptic --scene "$scene" --device udp://127.0.0.1:9 --duration 1 --stiffness 5000
expect_usage_error "--progress-every must be 0 (none) or in" "$bin/fabric-client" haptic --scene "$scene" --device udp://127.0.0.1:9 --duration 1 --progress-every 0.01
expect_usage_error "unknown option --stifness" "$bin/fabric-client" haptic --scene "$scene" --device udp://127.0.0.1:9 --duration 1 --stifness 5
expect_usage_error "unknown script" "$bin/fabric-device-emulator" --port 9 --script dance --duration 1
expect_usage_error "--port must be" "$bin/fabric-device-emulator" --port 0 --script press --duration 1
expect_usage_error "probabilities" "$bin/fabric-device-emulator" --port 9 --script press --duration 1 --loss 1.5
expect_usage_error "three numbers" "$bin/fabric-device-emulator" --port 9 --script press --duration 1 --origin 1,2
"$bin/fabric-client" haptic --scene /nonexistent.json --device udp://127.0.0.1:9 --duration 1 2> "$tmp/err"
[ $? -eq 1 ] && grep -q "cannot read" "$tmp/err" || fail "missing scene: $(cat "$tmp/err")"

# a short session between the two processes
port=$((20000 + RANDOM % 20000))
"$bin/fabric-device-emulator" --port "$port" --script pinch --duration 2.5 --record "$tmp/device.json" \
  --duplicate 0.05 --reorder 0.05 > /dev/null &
emulator=$!
sleep 0.2
"$bin/fabric-client" haptic --scene "$scene" --device "udp://127.0.0.1:$port" --duration 2 \
  --record "$tmp/session.json" --max-iterations 20 --progress-every 0.5 \
  > "$tmp/summary.json" 2> "$tmp/progress" || fail "fabric-client session"
wait "$emulator" || fail "emulator session"
# the summary on stdout, a progress line every half second on stderr
python3 -c 'import json, sys; json.load(open(sys.argv[1]))["achieved_rate_hz"]' "$tmp/summary.json" \
  || fail "the session's summary on stdout"
[ "$(grep -c '^fabric-client: [0-9.]* s: [0-9.]* Hz, deadlines missed [0-9]* ([0-9.]* %), step median' "$tmp/progress")" -ge 2 ] \
  || { cat "$tmp/progress"; fail "progress lines on stderr"; }
# counts need only some 10 periods a second: nothing here depends on the machine's speed
python3 - "$tmp/session.json" "$tmp/device.json" <<'PY' || fail "records"
import json, math, sys
s = json.load(open(sys.argv[1])); d = json.load(open(sys.argv[2]))
assert s["format"] == "fabrichand.haptic-session", s["format"]
assert s["summary"]["link"]["accepted"] > 20, s["summary"]["link"]
n = len(s["samples"]["tick"])
assert n > 20 and all(len(f["force"]) == n for f in s["samples"]["fingers"])
limit = s["options"]["guard"]["max_force"]
for f in s["samples"]["fingers"]:
    for v in f["force"]:
        assert all(math.isfinite(x) for x in v) and math.sqrt(sum(x * x for x in v)) <= limit + 1e-12
assert d["forces_finite"] is True and d["received"]["accepted"] > 20, d["received"]
assert d["sent"]["duplicated"] > 0 and s["summary"]["link"]["duplicate"] > 0
PY

[ "$failures" -eq 0 ] && echo "cli_test: all checks passed"
exit "$failures"

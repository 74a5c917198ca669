#!/usr/bin/env bash
# fabric-sim as a user meets it: help, clear errors with exit status 2, and a complete result.
set -u
sim="$1"; examples="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
check() {  # check NAME EXPECTED_STATUS GREP_PATTERN -- command...
  local name=$1 want=$2 pattern=$3; shift 4
  local out status
  out=$("$@" 2>&1); status=$?
  if [ "$status" -eq "$want" ] && grep -q -- "$pattern" <<<"$out"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1)); echo "FAIL $name: status $status (want $want), output:"; echo "$out" | head -5
  fi
}
check help 0 "Usage:" -- "$sim" --help
check no-command 2 "missing command" -- "$sim"
check unknown-option 2 "unknown option" -- "$sim" run "$examples/hanging-cloth.json" --steps 3 --bogus
check both-modes 2 "exactly one of" -- "$sim" run "$examples/hanging-cloth.json" --steps 3 --until-rest
check missing-file 2 "cannot read scene file" -- "$sim" run "$tmp/none.json" --steps 3
printf '{"mesh": ' > "$tmp/broken.json"
check malformed 2 "malformed JSON" -- "$sim" run "$tmp/broken.json" --steps 3
sed 's/"density": 0.2/"density": -0.2/' "$examples/hanging-cloth.json" > "$tmp/negative.json"
check negative-density 2 "/material/density" -- "$sim" run "$tmp/negative.json" --steps 3
sed 's/"resolution": \[32, 32\]/"resolution": [32, "many"]/' "$examples/hanging-cloth.json" > "$tmp/type.json"
check schema-type 2 "schema violation" -- "$sim" run "$tmp/type.json" --steps 3
check check 0 "components: membrane, bending, gravity, pins" -- "$sim" check "$examples/hanging-cloth.json"
check run 0 "ran 20 steps" -- "$sim" run "$examples/figure8-press.json" --steps 20 --quiet --output "$tmp/out.json"
if python3 - "$tmp/out.json" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
assert len(r["positions"]) == 1024 and all(math.isfinite(c) for p in r["positions"] for c in p)
assert r["steps"] == 20 and abs(r["time"] - 0.02) < 1e-12
assert set(r["components"]) >= {"membrane", "bending", "membrane_damping", "fingers", "pins"}
for key in ("median", "p99", "max"): assert r["step_time_us"][key] > 0
for key in ("kinetic", "elastic", "bending", "gravitational"): assert key in r["energies"]
assert len(r["pins"]["vertices"]) == 63 and r["fingers"][0]["name"] == "index"
assert len(r["fingers"][0]["force_history"]["samples"]) == 2
PY
then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL result-json"; fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

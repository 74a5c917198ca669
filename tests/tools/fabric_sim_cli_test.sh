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
# renumber: clear errors, and a 12 x 12 grid numbered at random comes back row by row (the
# bandwidth of a row and one), with the note on check before and none after
check renumber-missing 2 "cannot read OBJ file" -- "$sim" renumber "$tmp/none.obj" "$tmp/out.obj"
check renumber-warp 2 "needs a non-zero direction" -- "$sim" renumber "$tmp/none.obj" "$tmp/out.obj" --warp 0,0,0
python3 - "$tmp/shuffled.obj" <<'PY'
import random, sys
n = 12
number = list(range(n * n))  # number[row-major index] = the file's index
random.Random(1).shuffle(number)
old_of_new = sorted(range(n * n), key=lambda v: number[v])
with open(sys.argv[1], "w") as f:
    for v in old_of_new:
        f.write("v %r %r 0\n" % (0.1 * (v % n) / (n - 1), 0.1 * (v // n) / (n - 1)))
    for j in range(n - 1):
        for i in range(n - 1):
            a, b, c, d = i + n * j, i + 1 + n * j, i + 1 + n * (j + 1), i + n * (j + 1)
            for t in ((a, b, c), (a, c, d)):
                f.write("f %d %d %d\n" % tuple(number[x] + 1 for x in t))
PY
sed 's|"mesh": {[^}]*}}|"mesh": {"obj": "shuffled.obj", "warp": [1, 0, 0]}|; s|"pin": {[^}]*}|"pin": {"vertices": [0]}|' \
  "$examples/hanging-cloth.json" > "$tmp/shuffled.json"
check numbering-note 0 "fabric-sim renumber" -- "$sim" check "$tmp/shuffled.json"
check renumber 0 "bandwidth [0-9]* -> 13;" -- "$sim" renumber "$tmp/shuffled.obj" "$tmp/rows.obj" --map "$tmp/map.json"
sed 's|shuffled.obj|rows.obj|' "$tmp/shuffled.json" > "$tmp/rows.json"
if "$sim" check "$tmp/rows.json" 2>&1 | grep -q "note:"; then
  fail=$((fail + 1)); echo "FAIL renumbered-no-note"
else
  pass=$((pass + 1))
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

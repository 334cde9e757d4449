#!/usr/bin/env bash
# hertz static, modes, frf, campbell and run --start from the command line: numbers, JSON shape,
# exit codes and messages.   usage: linear_cli_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$2
. "$(dirname "$0")/test_lib.sh"
M=$SRC/tests/models
T=$SRC/models/examples/two_mass.lua
G=$SRC/models/gearbox_24dof.lua

# expect RC SUBSTRING -- ARGS...: exit status and a line of stderr
expect() {
  local rc=$1 want=$2
  shift 3
  "$HERTZ" "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -eq "$rc" ] && grep -qF -- "$want" "$work/err"; then ok "$* -> exit $got: $(grep -F -- "$want" "$work/err" | head -1 | cut -c1-110)"
  else bad "$*: exit $got (want $rc), stderr: $(head -c 300 "$work/err")"; fi
}
expect 2 "no equilibrium: 'free.x' can move freely" -- static "$M/free_body.lua"
expect 2 "drive and load do not balance" -- static "$M/unbalanced_drive.lua"
expect 2 "no equilibrium" -- modes "$M/free_body.lua"
expect 1 "--count expects a whole number from 1 to 1000000, got '0'" -- modes "$T" --count 0
expect 1 "--range expects A:B:N" -- campbell "$T" --param k --range 1:2
# the work of the dense and sparse linear algebra is bounded before it is done
CH=$SRC/bench/models/spring_chain.lua
expect 1 "hertz: error: modes: the damped state-space eigenproblem of 3000 DOFs costs about 5.4e+03 GFLOP, above the limit of 300 GFLOP (raise it with HERTZ_MAX_LINEAR_GFLOP)" -- modes "$CH" --set bodies=3000
expect 1 "hertz: error: frf: 1000000 frequencies of the 3000-DOF dynamic stiffness cost about 3.58e+03 GFLOP (0.00358 per frequency), above the limit of 300 GFLOP (raise it with HERTZ_MAX_LINEAR_GFLOP, or ask for fewer points)" -- frf "$CH" --set bodies=3000 --input m1.x --output m2.x --points 1000000 --out "$work/big.csv"
expect 1 "no DOF named 'm3.x'" -- frf "$T" --input m3.x --output m2.x
expect 1 "--start must be static or initial" -- run "$T" --start later
expect 1 'bad_start.lua:5: simulation: start must be "initial" or "static"' -- run "$M/bad_start.lua"

# static: the gearbox's mean mesh force is T2 / Rbg = 20 / (0.5 * 1.5e-3 * 84 * cos 20 deg)
"$HERTZ" static "$G" --json >"$work/st.json" 2>/dev/null
f=$(grep -o '"mesh": {"force": [-0-9.e+]*' "$work/st.json" | grep -o '[-0-9.e+]*$')
if awk -v f="$f" 'BEGIN { w = 20 / (0.5 * 1.5e-3 * 84 * cos(20 * atan2(1, 1) / 45)); exit !(f > 0 && (f - w) / w < 1e-6 && (w - f) / w < 1e-6) }'; then
  ok "static --json: mean mesh force $f N = T2/Rbg"
else bad "static --json: mesh force '$f'"; fi
grep -q '"converged": true' "$work/st.json" && grep -q '"reference_dof": "pinion.theta"' "$work/st.json" &&
  ok "static --json: converged, the pinion's angle held" || bad "static --json: $(head -c 200 "$work/st.json")"

# modes --json in the documented shape; --set reaches the model (k x4 doubles every frequency)
"$HERTZ" modes "$T" --json >"$work/m1.json" && "$HERTZ" modes "$T" --json --set k=4e4 >"$work/m4.json"
f1=$(grep -o '"frequency_hz": [0-9.e+-]*' "$work/m1.json" | head -1 | grep -o '[0-9.e+-]*$')
f4=$(grep -o '"frequency_hz": [0-9.e+-]*' "$work/m4.json" | head -1 | grep -o '[0-9.e+-]*$')
if awk -v a="$f1" -v b="$f4" 'BEGIN { w = 100 * (sqrt(5) - 1) / 2 / (8 * atan2(1, 1)); exit !((a - w) / w < 1e-9 && (w - a) / w < 1e-9 && (b / a - 2) < 1e-9 && (2 - b / a) < 1e-9) }'; then
  ok "modes --json: two_mass mode 1 at $f1 Hz (closed form), $f4 Hz with --set k=4e4"
else bad "modes --json: $f1, $f4"; fi
grep -q '"shape": {"m1.x": ' "$work/m1.json" && grep -q '"energy": {"k1": ' "$work/m1.json" &&
  grep -q '"damping_ratio": ' "$work/m1.json" && grep -q '"multiplicity": 1' "$work/m1.json" &&
  ok "modes --json: shape by DOF, energy by element, damping ratio, multiplicity" || bad "modes --json shape: $(head -c 300 "$work/m1.json")"
[ "$("$HERTZ" modes "$M/iso_pair.lua" --json | grep -c '"multiplicity": 2')" -eq 4 ] &&
  ok "modes: iso_pair's two degenerate pairs, multiplicity 2" || bad "iso_pair multiplicities"

# --at TIME: linearised at the state a run reaches; a linear model has the same modes anywhere
fa=$("$HERTZ" modes "$T" --at 0.05 --json | grep -o '"frequency_hz": [0-9.e+-]*' | head -1 | grep -o '[0-9.e+-]*$')
[ "$fa" = "$f1" ] && ok "modes --at 0.05: $fa Hz, as at the static point" || bad "modes --at 0.05: $fa vs $f1"

# run --start static begins at the equilibrium: two_mass's 1 mm initial displacement is gone
"$HERTZ" run "$T" --start static --t-end 0.01 --out "$work/s.csv" -q && x=$(sed -n 2p "$work/s.csv" | cut -d, -f2)
awk -v x="$x" 'BEGIN { exit !(x * x < 1e-24) }' && ok "run --start static: x1(0) = $x" || bad "run --start static: x1(0) = $x"
grep -q "start: static" "$work/s.csv.yaml" && ok "sidecar records start: static" || bad "sidecar: no start"
"$HERTZ" run --from "$work/s.csv.yaml" --out "$work/s2.csv" -q && cmp -s "$work/s.csv" "$work/s2.csv" &&
  ok "run --from the sidecar starts at the static point again: bit-identical" || bad "run --from: differs"

# frf: at high frequency the direct accelerance of a mass is 1/m
"$HERTZ" frf "$T" --input m2.x --output m2.x --range 900:1000 --points 3 --out "$work/f.csv" >/dev/null
a=$(tail -1 "$work/f.csv" | cut -d, -f4)
awk -v a="$a" 'BEGIN { exit !(a > 0.99 && a < 1.01) }' && ok "frf: |a/F| -> 1/m at 1 kHz ($a)" || bad "frf: $a"

# campbell: the two_mass frequencies scale with sqrt(k)
"$HERTZ" campbell "$T" --param k --range 1e4:4e4:2 --out "$work/c.csv" >/dev/null
r=$(awk -F, 'NR == 2 { a = $2 } NR == 3 { b = $2 } END { print b / a }' "$work/c.csv")
awk -v r="$r" 'BEGIN { exit !(r > 1.9999999 && r < 2.0000001) }' && ok "campbell: mode 1 doubles from k = 1e4 to 4e4" || bad "campbell ratio $r"
finish

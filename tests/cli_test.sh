#!/usr/bin/env bash
# CLI behaviour: bad input gives a clear one-line message and a non-zero exit with nothing
# written; good input works; two runs are bit-identical.   usage: cli_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$2
BAD=$SRC/tests/models/bad
. "$(dirname "$0")/test_lib.sh"

# expect_error NAME WANT_RC MESSAGE_SUBSTRING -- ARGS...
expect_error() {
  local name=$1 want_rc=$2 want=$3
  shift 4
  rm -f "$work"/out*
  "$HERTZ" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  local msg
  msg=$(grep 'hertz: error\|^hertz [a-z]*:' "$work/stderr" | head -1)
  if [ "$rc" -ne "$want_rc" ]; then
    bad "$name: exit $rc, want $want_rc ($(head -c 300 "$work/stderr"))"
  elif ! grep -qF -- "$want" "$work/stderr"; then
    bad "$name: message '$msg' lacks '$want'"
  elif [ "$(grep -c 'hertz: error' "$work/stderr")" -gt 1 ]; then
    bad "$name: more than one error line"
  elif ls "$work"/out* >/dev/null 2>&1; then
    bad "$name: left files behind: $(ls "$work"/out*)"
  else
    ok "$name -> $msg"
  fi
}

O="--out $work/out.csv"
expect_error "lua syntax error" 1 "syntax.lua:3: '}' expected" -- run "$BAD/syntax.lua" $O
expect_error "unknown element type" 1 "unknown_type.lua:3: 'gearbox' is not defined" -- run "$BAD/unknown_type.lua" $O
expect_error "unknown element parameter" 1 "unknown parameter 'stiffnes' (known: a, b, k, c)" -- run "$BAD/unknown_key.lua" $O
expect_error "missing parameter" 1 "missing_param.lua:3: element 'spring_1' (spring): parameter 'k' is required" -- run "$BAD/missing_param.lua" $O
expect_error "negative mass" 1 "negative_mass.lua:2: element 'm' (body): parameter 'mass' must be in [0, inf] kg, got -1" -- run "$BAD/negative_mass.lua" $O
expect_error "zero stiffness" 1 "zero_stiffness.lua:3: element 's1' (spring): parameter 'k' must be in (0, inf] N/m, got 0" -- run "$BAD/zero_stiffness.lua" $O
expect_error "dangling DOF" 1 "dangling.lua:3: element 's1' (spring): parameter 'b': no DOF named 'm3.x'" -- run "$BAD/dangling.lua" $O
expect_error "unknown --set name" 1 "set stiffness: the model declares no parameter 'stiffness' (it has: mass, k, c, x0_mm)" -- run "$SRC/models/examples/two_mass.lua" --set stiffness=3 $O
expect_error "non-numeric --set" 1 "param 'k' expects a number in N/m, got 'stiff'" -- run "$SRC/models/examples/two_mass.lua" --set k=stiff $O
expect_error "out-of-range --set" 1 "param 'mass' = -2 is out of range [0, inf] kg" -- run "$SRC/models/examples/two_mass.lua" --set mass=-2 $O
expect_error "os.execute refused" 1 "os_execute.lua:2: 'os' is not available: model files run in a sandbox" -- run "$BAD/os_execute.lua" $O
expect_error "io.open refused" 1 "io_open.lua:2: 'io' is not available" -- run "$BAD/io_open.lua" $O
expect_error "bytecode refused" 1 "attempt to load a binary chunk" -- run "$BAD/bytecode.lua" $O
expect_error "endless loop stopped" 1 "endless.lua:3: instruction limit exceeded" -- run "$BAD/endless.lua" $O
expect_error "memory bounded" 1 "exceeded its memory limit (256 MiB)" -- run "$BAD/memory.lua" $O
expect_error "numerical blow-up" 2 "element 'unstable' (spring, $BAD/blowup.lua:5) produced a non-finite force on v[m.x]" -- run "$BAD/blowup.lua" $O
expect_error "missing model file" 3 "cannot open model file" -- run "$work/nope.lua" $O
expect_error "bad --out format" 1 "unknown format (use .csv or .npy)" -- run "$SRC/models/examples/two_mass.lua" --out "$work/out.txt"
expect_error "unknown flag" 1 "unknown argument '--frobnicate'" -- run "$SRC/models/examples/two_mass.lua" --frobnicate
expect_error "bad --solver" 1 "--solver must be cvode, ida or erk" -- run "$SRC/models/examples/two_mass.lua" --solver rk4 $O
expect_error "constraint needs ida" 1 "use solver ida" -- run "$SRC/tests/models/drive_ida.lua" $O
expect_error "too much work" 2 "too much work" -- run "$SRC/models/examples/two_mass.lua" --max-steps 3 $O

# blow-up message names the time
grep -q "failed at t = 0.0" "$work/stderr" 2>/dev/null || true
"$HERTZ" run "$BAD/blowup.lua" --out "$work/b.csv" 2>"$work/err" >/dev/null
if grep -qE "CVODE failed at t = 0\.0[0-9]+ s" "$work/err"; then ok "blow-up reports the time"; else bad "blow-up time: $(cat "$work/err")"; fi

# --help on every command, exit 0
for c in run params check elements; do
  if "$HERTZ" $c --help | grep -q "usage: hertz $c"; then ok "hertz $c --help"; else bad "hertz $c --help"; fi
done

# check on the shipped example
"$HERTZ" check "$SRC/models/examples/two_mass.lua" >"$work/check" 2>&1
if grep -q "^DOFs        2$" "$work/check" && grep -q "pattern     complete" "$work/check" &&
   grep -qE "worst relative difference [0-9.e-]+" "$work/check"; then ok "check two_mass: 2 DOFs, pattern complete"
else bad "check two_mass: $(cat "$work/check")"; fi

# params lists declared parameters with units
if "$HERTZ" params "$SRC/models/examples/two_mass.lua" --set k=2e4 | grep -qE "^k +20000 +10000 +N/m"; then ok "params shows value, default, unit"
else bad "params: $("$HERTZ" params "$SRC/models/examples/two_mass.lua" --set k=2e4)"; fi

# determinism: two runs bit-identical (CSV and NPY)
for ext in csv npy; do
  "$HERTZ" run "$SRC/models/examples/two_mass.lua" --set x0_mm=2 --out "$work/r1.$ext" -q &&
  "$HERTZ" run "$SRC/models/examples/two_mass.lua" --set x0_mm=2 --out "$work/r2.$ext" -q
  if cmp -s "$work/r1.$ext" "$work/r2.$ext"; then ok "two $ext runs bit-identical"; else bad "$ext runs differ"; fi
done
# the sidecar records the override and the solver; no temporary files remain
if grep -q "x0_mm: 2" "$work/r1.csv.yaml" && grep -q "overridden: true" "$work/r1.csv.yaml" &&
   grep -q "integrator: cvode" "$work/r1.csv.yaml"; then ok "sidecar records parameters and solver"
else bad "sidecar: $(cat "$work/r1.csv.yaml")"; fi
if ls "$work"/*.tmp-* >/dev/null 2>&1; then bad "temporary files left"; else ok "no temporary files left"; fi
# CSV: header, 2000 samples at 2 kHz, t in column 1
rows=$(($(wc -l <"$work/r1.csv") - 1))
hdr=$(head -1 "$work/r1.csv")
if [ "$rows" -eq 2000 ] && [ "$hdr" = "t,x1,x2,a2,f2" ]; then ok "csv: header '$hdr', $rows rows"; else bad "csv: header '$hdr', $rows rows"; fi

# figures: written, not empty, real PNG / SVG
"$HERTZ" run "$SRC/models/examples/two_mass.lua" --out "$work/p1.csv" -q
"$HERTZ" run "$SRC/models/examples/two_mass.lua" --set k=2e4 --out "$work/p2.csv" -q
"$HERTZ" plot "$work/p1.csv" "$work/p2.csv" --channel x1 --band 1:500 --out "$work/fig.png" >/dev/null 2>&1
"$HERTZ" plot "$work/p1.csv" "$work/p2.csv" --channel x1 --out "$work/trend.svg" --trend k --at nothing.here >/dev/null 2>"$work/err"
if [ "$(head -c 8 "$work/fig.png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] && [ "$(stat -c %s "$work/fig.png")" -gt 20000 ]; then
  ok "plot writes a PNG ($(stat -c %s "$work/fig.png") bytes)"
else bad "plot PNG"; fi
grep -q "no frequency 'nothing.here'" "$work/err" && ok "plot --trend names a missing frequency" || bad "plot trend error: $(cat "$work/err")"
"$HERTZ" plot "$work/p1.csv" --channel x1 --band 1:500 --out "$work/fig.svg" >/dev/null 2>&1
grep -q "<svg" "$work/fig.svg" 2>/dev/null && [ "$(stat -c %s "$work/fig.svg")" -gt 20000 ] && ok "plot writes an SVG" || bad "plot SVG"

# reproducibility: the reference model's sidecar records every declared parameter, and a rerun
# from it gives the same data file
G=$SRC/models/gearbox_24dof.lua
"$HERTZ" run "$G" --set defect=inner --set load_Nm=35 --settle 0 --t-end 0.02 --out "$work/g1.npy" -q 2>/dev/null
names=$("$HERTZ" params "$G" 2>/dev/null | awk 'NR > 1 {print $1}')
missing=0
for n in $names; do grep -q "^  $n: " "$work/g1.npy.yaml" || missing=$((missing + 1)); done
if [ -n "$names" ] && [ "$missing" -eq 0 ]; then ok "gearbox sidecar records all $(echo $names | wc -w) parameters"
else bad "gearbox sidecar lacks $missing of the declared parameters"; fi
(cd "$work" && "$HERTZ" run --from g1.npy.yaml --out g2.npy -q 2>"$work/err")
rc=$?
if [ $rc -eq 0 ] && cmp -s "$work/g1.npy" "$work/g2.npy"; then ok "rerun from the sidecar is bit-identical"; else bad "rerun from the sidecar: rc $rc, $(tail -3 "$work/err")"; fi
# the interface names scripts rely on
for n in speed_rpm load_Nm defect defect_bearing defect_width_mm defect_depth_mm defect_angle_deg spall spall_width_mm spall_depth_mm spall_length_mm sensor; do
  echo "$names" | grep -qx "$n" || bad "gearbox lacks parameter $n"
done
head -1 "$work/g1.npy" >/dev/null
if "$HERTZ" check "$G" 2>/dev/null | grep -q "^DOFs        24$"; then ok "gearbox_24dof: 24 DOFs"; else bad "gearbox DOF count"; fi

# --step-log: one line per accepted step but the last; consecutive times differ by the logged
# step; orders in the method's range; the hook does not change the data file
M=$SRC/models/examples/two_mass.lua
"$HERTZ" run "$M" --t-end 0.2 --out "$work/s0.csv" -q
for sv in cvode:1:5 ida:1:5 erk:6:6; do
  IFS=: read -r name qlo qhi <<<"$sv"
  "$HERTZ" run "$M" --solver "$name" --t-end 0.2 --out "$work/s.csv" --step-log "$work/steps.csv" -q
  steps=$(awk '/^  steps:/ {print $2}' "$work/s.csv.yaml")
  verdict=$(awk -F, -v qlo="$qlo" -v qhi="$qhi" -v tend=0.2 '
    NR == 1 { if ($0 != "t,h,order,err_test_fails") { print "header " $0; exit } next }
    { if (NR > 2 && ($1 <= tp || ($1 - tp - $2) * ($1 - tp - $2) > 1e-24 * $1 * $1)) { print "line " NR ": t " $1 " after " tp " with h " $2; exit }
      if ($3 < qlo || $3 > qhi) { print "line " NR ": order " $3; exit }
      if ($4 < fp) { print "line " NR ": failures went down"; exit }
      tp = $1; fp = $4; n++ }
    END { if (tp > tend) print "past t_end: " tp; print "lines " n }' "$work/steps.csv" | tr '\n' ' ')
  if [ "$verdict" = "lines $((steps - 1)) " ]; then ok "--step-log $name: $((steps - 1)) steps logged of $steps, times and orders consistent"
  else bad "--step-log $name: $verdict (sidecar steps $steps)"; fi
done
"$HERTZ" run "$M" --t-end 0.2 --out "$work/s1.csv" --step-log "$work/steps.csv" -q
cmp -s "$work/s0.csv" "$work/s1.csv" && ok "--step-log leaves the data file bit-identical" || bad "--step-log changed the data file"
# a failed run keeps its step log (that is when it is wanted), and writes no data
"$HERTZ" run "$M" --max-steps 3 --out "$work/out.csv" --step-log "$work/fail.csv" -q 2>/dev/null
n=$(($(wc -l <"$work/fail.csv") - 1))
if [ ! -e "$work/out.csv" ] && [ "$n" -ge 2 ]; then ok "failed run: no data, $n steps in its log"; else bad "failed run: data $(ls "$work"/out.csv 2>&1), $n logged"; fi
expect_error "unwritable --step-log" 1 "--step-log $work/no/such/dir/steps.csv: cannot write" -- run "$M" $O --step-log "$work/no/such/dir/steps.csv"

# the generated scaling model passes the Jacobian check at several sizes, at a state reached by
# integrating (bearings loaded, shafts turned), and the check can fail: at --tol 1e-12 it does
CH=$SRC/bench/models/shaft_chain.lua
for n in 2 8 30 300; do
  "$HERTZ" check "$CH" --set nodes=$n --at 0.005 >"$work/chk" 2>&1
  rc=$?
  dofs=$(awk '/^DOFs/ {print $2}' "$work/chk")
  worst=$(sed -n 's/^fd check    worst relative difference \([0-9.e+-]*\).*/\1/p' "$work/chk")
  if [ $rc -eq 0 ] && grep -q "^pattern     complete" "$work/chk" && grep -qE "^state       after 0.005001 s \([1-9][0-9]* steps\)" "$work/chk"; then
    ok "shaft_chain nodes=$n ($dofs DOF): FD Jacobian check after 5 ms, worst $worst, pattern complete"
  else bad "shaft_chain nodes=$n check: rc $rc, $(tr '\n' ' ' <"$work/chk")"; fi
done
"$HERTZ" check "$CH" --set nodes=8 --at 0.005 --tol 1e-12 >/dev/null 2>"$work/err"
rc=$?
if [ $rc -ne 0 ] && grep -q "analytic and finite-difference Jacobians differ by" "$work/err"; then ok "check fails at --tol 1e-12 (exit $rc)"
else bad "check at --tol 1e-12: rc $rc, $(cat "$work/err")"; fi

# --linsol lapack (LAPACK's blocked LU) integrates the same trajectory as SUNDIALS' dense LU, to
# the integration error at rtol 1e-6 (different round-off takes different steps: KLU and dense
# differ by 4e-4 of the range of the worst channel here too)
G=$SRC/models/gearbox_24dof.lua
for ls in dense lapack; do
  "$HERTZ" run "$G" --set defect=outer --t-end 0.002 --settle 0 --linsol $ls --out "$work/ls_$ls.npy" -q 2>/dev/null
done
if grep -q "linear_solver: lapack" "$work/ls_lapack.npy.yaml" && /usr/bin/python3 - "$work/ls_dense.npy" "$work/ls_lapack.npy" <<'PYEOF'
import sys, numpy as np
a, b = np.load(sys.argv[1]), np.load(sys.argv[2])
d = float(np.max(np.abs(a - b) / (np.abs(a).max(axis=0) + 1e-300)))
sys.exit(0 if a.shape == b.shape and a.shape[0] == 40 and d < 2e-3 else 1)
PYEOF
then ok "--linsol lapack: the same 40 samples as --linsol dense (within 2e-3 of each channel's range)"
else bad "--linsol lapack differs from dense, or its sidecar does not name it"; fi

# every shipped gearbox takes roller bearings and the shaft-rate excitation (their defaults add
# nothing: the default runs are unchanged)
out=$("$HERTZ" check "$SRC/models/two_stage.lua" --set bearing_type=roller --set unbalance_g_mm=10 --set misalignment_um=5 2>&1)
if grep -q "roller_bearing 6 unbalance 3 misalignment 1" <<<"$out"; then ok "two_stage: bearing_type=roller, unbalance and misalignment elements"
else bad "two_stage roller/shaft-rate: $(grep elements <<<"$out")"; fi
out=$("$HERTZ" check "$SRC/models/planetary.lua" --set unbalance_g_mm=10 --set slip=0.01 2>&1)
if grep -q "ball_bearing 3 gear_mesh 6 unbalance 2" <<<"$out"; then ok "planetary: unbalance on the sun and the carrier"
else bad "planetary shaft-rate: $(grep elements <<<"$out")"; fi
out=$("$HERTZ" check "$SRC/models/planetary.lua" --set bearing_type=roller --set fault=planet_bearing_outer 2>&1)
if grep -q "gear_mesh 6 roller_bearing 3 pin 3" <<<"$out" && grep -q "^pattern     complete" <<<"$out"; then
  ok "planetary: roller planet bearings (outer race turning with the planet), pattern complete"
else bad "planetary rollers: $(grep -E 'elements|fd check|pattern' <<<"$out")"; fi

# every shipped model passes the Jacobian check where its runs start (a static start: at the
# operating point, the meshes loaded)
for f in "$SRC"/models/*.lua "$SRC"/models/examples/*.lua; do
  out=$("$HERTZ" check "$f" 2>&1); rc=$?
  worst=$(sed -n 's/^fd check    worst relative difference \([0-9.e+-]*\).*/\1/p' <<<"$out")
  if [ $rc -eq 0 ] && [ -n "$worst" ]; then ok "check $(basename "$f"): worst $worst"
  else bad "check $(basename "$f"): rc $rc, $(grep -E 'fd check|element |error' <<<"$out" | tr '\n' ' ')"; fi
done
# a journal centred in a bearing without clearance: every contact at its edge, where the force
# goes as delta^1.5 (ball) or delta^(10/9) (roller) and the differences converge to the analytic
# 0 only as h^0.5 or h^(1/9); the check passes on their limit and names the kink's order
for pair in "bearing_static:0.50" "roller_static:0.11"; do
  out=$("$HERTZ" check "$SRC/tests/models/${pair%%:*}.lua" 2>&1); rc=$?
  if [ $rc -eq 0 ] && grep -qE "^kinks       [0-9]+ entries where the force is not smooth \(a contact exactly at its edge\): the differences converge to the analytic value like h\^${pair##*:}, e.g. d v\[journal\.[xy]\] / d q\[journal\.[xy]\]$" <<<"$out"; then
    ok "check ${pair%%:*}: contacts at their edge pass as kinks of order h^${pair##*:}"
  else bad "check ${pair%%:*} at the contact edge: rc $rc, $(grep -E 'fd check|kinks|error' <<<"$out" | tr '\n' ' ')"; fi
done
# a static start that fails: the check falls back to the initial values and says why
cat >"$work/free_static.lua" <<'EOF'
model "free_static"
local b = body{name = "b", dofs = {"x"}, mass = 1}
force{name = "push", dof = b.x, value = 10}
simulation{start = "static"}
EOF
out=$("$HERTZ" check "$work/free_static.lua" 2>&1); rc=$?
if [ $rc -eq 0 ] && grep -q "^state       the initial values: the static start failed (static: no equilibrium: 'b.x' can move freely" <<<"$out"; then
  ok "check: a failed static start falls back to the initial values"
else bad "check with a failing static start: rc $rc, $(tr '\n' ' ' <<<"$out")"; fi
if "$HERTZ" check "$SRC/models/gearbox_24dof.lua" | grep -q '^state       the static operating point'; then
  ok "check gearbox_24dof: at the static operating point"
else bad "check gearbox_24dof does not start at the static operating point"; fi

# the carried meshes' Jacobian passes the check at the start (the ring meshes exactly at their
# contact edge: one-sided differences) and after 3 ms, with ball and roller planet bearings; a
# failing check names the elements behind the worst entry, each with its share
for bt in ball roller; do
  for at in 0 0.003; do
    out=$("$HERTZ" check "$SRC/models/planetary.lua" --set bearing_type=$bt --at $at 2>&1); rc=$?
    worst=$(sed -n 's/^fd check    worst relative difference \([0-9.e+-]*\).*/\1/p' <<<"$out")
    if [ $rc -eq 0 ] && /usr/bin/python3 -c "import sys; sys.exit(0 if float('$worst') < 1e-4 else 1)"; then
      ok "planetary ($bt bearings) Jacobian check at t = $at s: worst $worst"
    else bad "planetary ($bt) check at $at: rc $rc, $(grep -E 'fd check|element ' <<<"$out" | tr '\n' ' ')"; fi
  done
done
out=$("$HERTZ" check "$SRC/models/planetary.lua" --at 0.003 --tol 1e-9 2>&1); rc=$?
if [ $rc -ne 0 ] && grep -qE "^  element   '[a-z_0-9]+' \([a-z_]+, [^ ]*models/planetary.lua:[0-9]+\): analytic [-0-9.e+]+, finite difference" <<<"$out"; then
  ok "a failing check names the elements of the worst entry"
else bad "check blame: rc $rc, $(tr '\n' ' ' <<<"$out")"; fi

finish

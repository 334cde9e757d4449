#!/usr/bin/env bash
# The operating point of planetary sets (physics.md 14.1-14.2): the shipped planetary model in every
# configuration, a 4-planet set written from the docs (its mesh and pin forces against the hand
# calculation, its torque balance), and a Campbell diagram that marks the values where the
# operating point fails and goes on.   usage: planetary_static_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$2
. "$(dirname "$0")/test_lib.sh"
P=$SRC/models/planetary.lua
S=$SRC/tests/models/planet_set.lua

# converged, and drive and load balance along the free rotation (to 1e-6 of the load scale)
static_ok() {
  local what=$1
  shift
  if "$HERTZ" static "$@" --json >"$work/st.json" 2>"$work/err" &&
    /usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
sys.exit(0 if r["converged"] and abs(r["net_load"]) <= 1e-6 * r["load_scale"] else 1)' "$work/st.json"; then
    ok "static $what: converged"
  else bad "static $what: $(head -c 300 "$work/err")"; fi
}
for N in 3 4 5; do
  for bt in ball roller; do static_ok "planetary planets=$N $bt" "$P" --set planets=$N --set bearing_type=$bt; done
done
for f in sun_spall planet_spall ring_spall planet_bearing_outer planet_bearing_inner; do
  static_ok "planetary fault=$f (roller, 5 planets)" "$P" --set fault=$f --set bearing_type=roller --set planets=5
done
static_ok "planetary load_Nm=0 (the planets held by their centripetal force alone)" "$P" --set load_Nm=0
static_ok "planetary damping=false" "$P" --set damping=false
static_ok "planetary mesh_stiffness=mean, 3000 rpm" "$P" --set mesh_stiffness=mean --set speed_rpm=3000
for rpm in 1500 2500 3000; do static_ok "planetary --mesh-angle 0 at $rpm rpm" "$P" --mesh-angle 0 --set speed_rpm=$rpm; done
"$HERTZ" modes "$P" --count 3 >/dev/null 2>"$work/err" && ok "modes planetary at its defaults" || bad "modes planetary: $(head -c 200 "$work/err")"

# the 4-planet set: sun mesh force = drive / (N rb_s), rb_s = 0.5 m z_s cos 20 deg; the pin carries
# both meshes' tangential forces, 2 F cos 20 deg, and the planet's centripetal force m w_c^2 a
"$HERTZ" static "$S" --json >"$work/s.json" 2>"$work/err"
if /usr/bin/python3 -c '
import json, math, sys
r = json.load(open(sys.argv[1]))["outputs"]
a0 = math.radians(20); rbs = 0.5 * 1.5e-3 * 24 * math.cos(a0); F = 20 / (4 * rbs)
wc = 1500 * math.pi / 30 * 24 / 96; Fp = math.hypot(2 * F * math.cos(a0), 0.3 * wc**2 * 1.5e-3 * 24)
f, p = r["sun_planet1"]["force"], r["pin1"]["force"]
print("  sun mesh %.6g N (want %.6g), pin %.6g N (want %.6g)" % (f, F, p, Fp))
sys.exit(0 if abs(f / F - 1) < 1e-6 and abs(p / Fp - 1) < 2e-3 else 1)' "$work/s.json"; then
  ok "planet_set: the mean mesh and pin forces of the hand calculation"
else bad "planet_set forces: $(head -c 300 "$work/err")"; fi
"$HERTZ" static "$S" --set brake_Nm=100 >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "carries a net torque of -20 N\*m (referred to 'carrier.theta'): drive and load do not balance" "$work/err" &&
  ok "planet_set brake 100 N*m against 4 x 20: net torque -20 N*m" || bad "planet_set unbalanced: $(head -c 300 "$work/err")"

# Campbell: the two unbalanced values are marked, the balanced one has its modes
"$HERTZ" campbell "$S" --param brake_Nm --range 60:100:3 --count 2 --out "$work/c.csv" >"$work/out" 2>"$work/err"
rc=$?
conv=$(awk -F, 'NR > 1 { printf "%s", $NF }' "$work/c.csv" 2>/dev/null)
m1=$(awk -F, 'NR > 1 { printf "%s ", $2 }' "$work/c.csv" 2>/dev/null)
if [ $rc -eq 0 ] && [ "$conv" = "010" ] && [ "$(head -1 "$work/c.csv" | awk -F, '{ print $NF }')" = converged ] &&
  grep -q "no operating point at 2 of 3 values of brake_Nm (60, 100)" "$work/out" &&
  grep -q "hertz: warning: campbell: at brake_Nm = 60: static: no equilibrium at the nominal speeds" "$work/err"; then
  ok "campbell: 2 of 3 values marked (converged = $conv, mode 1: $m1), exit 0"
else bad "campbell marking: rc $rc, converged '$conv', $(cat "$work/out" "$work/err" | head -c 400)"; fi
"$HERTZ" campbell "$S" --param brake_Nm --range 90:100:2 --out "$work/c2.csv" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "hertz: error: campbell: no value of brake_Nm from 90 to 100 has an operating point" "$work/err" &&
  ok "campbell: no value converges -> exit 2" || bad "campbell all failed: $(head -c 300 "$work/err")"

# the static solve's work budget: refused up front, or stopped, by the count of element evaluations
G=$SRC/models/gearbox_24dof.lua
HERTZ_STATIC_WORK_M=1 "$HERTZ" static "$G" --samples 8192 >/dev/null 2>"$work/err"
[ $? -eq 1 ] && grep -q "static: 8192 samples of 37 elements ask for about 1.82e+06 element evaluations, above the budget of 1e+06 (raise it with HERTZ_STATIC_WORK_M" "$work/err" &&
  ok "static: a solve above the work budget is refused before it starts" || bad "work estimate: $(head -c 300 "$work/err")"
HERTZ_STATIC_WORK_M=1 "$HERTZ" static "$G" --samples 4096 >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "static: no equilibrium within the work budget of 1e+06 element evaluations (4096 samples of 37 elements" "$work/err" &&
  ok "static: a solve that spends its work budget stops" || bad "work budget: $(head -c 300 "$work/err")"

# hertz check at an unloaded mesh: the deflection is exactly 0 (the contact's kink), a slope jump
"$HERTZ" check "$SRC/tests/models/unloaded_mesh.lua" >"$work/out" 2>"$work/err"
[ $? -eq 0 ] && grep -q "fd check    worst relative difference 0" "$work/out" &&
  grep -q "where the slope jumps (a linear contact exactly at its edge" "$work/out" &&
  ok "check unloaded_mesh: $(grep -o '[0-9]* of them where the slope jumps' "$work/out")" || bad "check unloaded_mesh: $(cat "$work/out" "$work/err" | tail -4)"
finish

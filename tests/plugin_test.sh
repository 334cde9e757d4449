#!/usr/bin/env bash
# Extending hertz: install into a temporary prefix, build the worked example element against the
# installed tree only (pkg-config), load it in a model, check its Jacobian and its physics (the
# Duffing backbone, energy); refuse bad plugins; build the embedding example and compare it with
# `hertz run`.      usage: plugin_test.sh BUILD_DIR SOURCE_DIR
set -u
BUILD=$(realpath "$1")
SRC=$(realpath "$2")
PY=/usr/bin/python3
. "$(dirname "$0")/test_lib.sh"

prefix=$work/prefix
cmake --install "$BUILD" --prefix "$prefix" >/dev/null || { echo "FAIL install"; echo "0 passed, 1 failed"; exit 1; }
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
H=$prefix/bin/hertz
[ -x "$H" ] && [ -f "$prefix/include/hertz/hertz_element.h" ] && [ -f "$prefix/share/hertz/models/gearbox_24dof.lua" ] &&
  pkg-config --exists hertz && ok "installed: binary, headers, models, hertz.pc" || bad "install layout"

# the worked example, against the installed headers only (no -I into the source tree)
plug=$work/plugins
mkdir -p "$plug"
CFLAGS=$(pkg-config --cflags hertz)
if cc -O2 -Wall -Wextra -shared -fPIC $CFLAGS "$SRC/examples/elements/cubic_spring.c" -o "$plug/libcubic_spring.so" 2>"$work/cc"; then
  ok "cubic_spring builds with \$(pkg-config --cflags hertz)"
else bad "plugin build: $(cat "$work/cc")"; fi
cp "$SRC/examples/elements/duffing.lua" "$work/"
export HERTZ_PLUGIN_PATH=$plug
if "$H" check "$work/duffing.lua" --set amplitude_mm=2 >"$work/check" 2>&1 && grep -q "pattern     complete" "$work/check"; then
  ok "plugin loads in a model; FD Jacobian: $(grep 'fd check' "$work/check" | sed 's/ *fd check *//')"
else bad "hertz check with the plugin: $(cat "$work/check")"; fi

if "$H" elements --plugin libcubic_spring.so cubic_spring 2>&1 | grep -q "k3 .*N/m^3"; then ok "hertz elements --plugin lists the plugin's parameters"
else bad "elements --plugin: $("$H" elements --plugin libcubic_spring.so cubic_spring 2>&1)"; fi

# physics: the Duffing backbone and energy conservation
for A in 0.3 1.0; do
  "$H" run "$work/duffing.lua" --set amplitude_mm=$A --rtol 1e-10 --out "$work/d$A.csv" -q 2>/dev/null
  if "$PY" - "$work/d$A.csv" "$A" <<'PY'
import sys, math, numpy as np
d = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
A, m, k1, k3 = float(sys.argv[2]) * 1e-3, 1.0, 1e4, 1e10
x, t = d["x"], d["t"]
up = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
tz = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
w_sim = 2 * math.pi * (len(tz) - 1) / (tz[-1] - tz[0])
w0 = math.sqrt(k1 / m)
mm = k3 * A * A / (2 * (k1 + k3 * A * A))
a, b = 1.0, math.sqrt(1 - mm)                 # K(m) by the arithmetic-geometric mean
for _ in range(30): a, b = (a + b) / 2, math.sqrt(a * b)
K = math.pi / (2 * a)
w_exact = math.pi * w0 * math.sqrt(1 + k3 * A * A / k1) / (2 * K)
E = d["E"]
drift = abs(E - E[0]).max() / E[0]
assert abs(w_sim - w_exact) / w_exact < 1e-5, (w_sim, w_exact)
assert w_sim > w0 * 1.01, "hardening spring should ring above w0"
assert drift < 1e-6, drift
print("A = %s mm: w = %.6f rad/s, exact %.6f (w0 = %.1f), energy drift %.1e" % (sys.argv[2], w_sim, w_exact, w0, drift))
PY
  then ok "Duffing backbone at $A mm matches the exact frequency to 1e-5, energy conserved"; else bad "Duffing physics at $A mm"; fi
done

# bad plugins: each refused with a clear message
refuse() { # NAME DEFINE MESSAGE
  local so=$plug/lib$2.so
  cc -shared -fPIC $CFLAGS -D$2 "$SRC/tests/plugins/bad_plugins.c" -o "$so" 2>/dev/null
  printf 'plugin "lib%s.so"\nlocal m = body{name = "m", dofs = {"x"}, mass = 1}\n' "$2" >"$work/bad.lua"
  "$H" check "$work/bad.lua" >/dev/null 2>"$work/err"
  local rc=$?
  if [ $rc -ne 0 ] && grep -qF -- "$3" "$work/err"; then ok "$1 -> $(head -1 "$work/err")"; else bad "$1: rc $rc, $(cat "$work/err")"; fi
}
refuse "wrong ABI version" BAD_ABI "built for element ABI 42, this hertz has ABI 3 (rebuild it)"
refuse "old ABI (before element states)" OLD_ABI "built for element ABI 1, this hertz has ABI 3 (rebuild it)"
refuse "missing symbol" NO_SYMBOL "does not export 'hze_plugin_entry'"
refuse "duplicate name" DUPLICATE "element type 'spring' already exists"
refuse "malformed table" MALFORMED "type 'no_declare' has no declare hook"
mkdir -p "$work/elsewhere"
cp "$plug/libcubic_spring.so" "$work/elsewhere/"
printf 'plugin "%s"\n' "$work/elsewhere/libcubic_spring.so" >"$work/outside.lua"
"$H" check "$work/outside.lua" >/dev/null 2>"$work/err"
if grep -q "not in the plugin path $plug" "$work/err"; then ok "outside the plugin path -> $(head -1 "$work/err")"; else bad "outside path: $(cat "$work/err")"; fi
printf 'plugin "../elsewhere/libcubic_spring.so"\n' >"$work/dotdot.lua"
(cd "$plug" && "$H" check "$work/dotdot.lua" >/dev/null 2>"$work/err")
if grep -q "not in the plugin path" "$work/err"; then ok "a relative path out of the plugin path is refused"; else bad "dotdot: $(cat "$work/err")"; fi

# embedding: build the example against the installed library, compare with hertz run
# (a sanitizer build's library needs the sanitizer runtime in the program too)
SAN=""
grep -q "^HERTZ_SANITIZE:BOOL=ON" "$BUILD/CMakeCache.txt" && SAN="-fsanitize=address,undefined"
if cc -O2 $SAN "$SRC/examples/embed/embed.c" $(pkg-config --cflags --libs hertz) -o "$work/embed" 2>"$work/cc"; then
  "$work/embed" "$SRC/models/examples/two_mass.lua" x2 k=2e4 >"$work/embed.csv" 2>/dev/null
  "$H" run "$SRC/models/examples/two_mass.lua" --set k=2e4 --out "$work/run.csv" -q 2>/dev/null
  cut -d, -f1,3 "$work/run.csv" >"$work/run_x2.csv"
  if cmp -s "$work/embed.csv" "$work/run_x2.csv"; then ok "embedding example (built with pkg-config --libs) reproduces hertz run exactly ($(($(wc -l <"$work/embed.csv") - 1)) samples)"
  else bad "embed output differs from hertz run"; fi
else bad "embed build: $(cat "$work/cc")"; fi

finish

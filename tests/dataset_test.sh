#!/usr/bin/env bash
# Sizes come from the model, hostile sidecars are refused, element tables reach the CLI:
#   - a 600-DOF and a 2,000-DOF model without channel{} (every DOF a channel) in a sweep,
#     --dry-run and a real tiny run;
#   - a sweep with more than 256 `set` entries runs, and its manifest rows (> 16 KiB) stay one row;
#   - `hertz run --from` a sidecar with a list where model.file should be: a clear error, exit 1,
#     nothing written; `hertz analyze` with a sidecar whose metadata is ill-typed: the same;
#   - a truncated NPY data file is an error, not a crash;
#   - `hertz tvms` reads the gear mesh's stiffness table through the element table hook.
#   usage: dataset_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$(realpath "$2")
S=$SRC/tests/sweeps
PY=/usr/bin/python3            # Debian's python3 with python3-numpy and python3-h5py
. "$(dirname "$0")/test_lib.sh"

# 1. 600 DOFs, no channel{}: validates (a fixed 512-entry channel table overflowed here)
out=$("$HERTZ" sweep "$S/dof600.yaml" --dry-run --jobs 1 2>"$work/err")
rc=$?
if [ $rc -eq 0 ] && [ "$out" = "1 cases, all valid" ]; then ok "600 DOFs without channel{}: --dry-run validates (exit 0)"
else bad "600 DOFs --dry-run: rc $rc, '$out', $(cat "$work/err")"; fi

# 2. 2,000 DOFs: --dry-run lists the axis, a real run stores 2,000 channels per case
out=$("$HERTZ" sweep "$S/dof2000.yaml" --dry-run --jobs 2 2>"$work/err")
rc=$?
if [ $rc -eq 0 ] && [ "$out" = "$(printf 'n (2): 2000 1999\n2 cases, all valid')" ]; then
  ok "2,000 DOFs without channel{}: --dry-run validates both cases"
else bad "2,000 DOFs --dry-run: rc $rc, '$out', $(cat "$work/err")"; fi
"$HERTZ" sweep "$S/dof2000.yaml" --out "$work/d2k" --jobs 2 >"$work/out" 2>"$work/err"
rc=$?
if [ $rc -eq 0 ] && grep -q "^hertz sweep: 2 cases run in .* 0 failed, 0 skipped; $work/d2k/manifest.csv$" "$work/out" &&
   "$PY" - "$work/d2k" <<'PY'
import csv, sys, h5py
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/manifest.csv")))
assert [r["status"] for r in rows] == ["ok", "ok"], rows
for r, n in zip(rows, (2000, 1999)):
    f = h5py.File(d + "/" + r["file"], "r")
    chans = [k for k in f.keys() if k != "t"]
    assert len(chans) == n, (len(chans), n)           # every DOF's displacement
    assert f["t"].shape == (2,) and f[chans[-1]].shape == (2,), f["t"].shape
    assert f.attrs["n"] == n and int(r["n"]) == n and int(r["samples"]) == 2
PY
then ok "2,000 DOFs: a real run writes 2,000 and 1,999 channels of 2 samples, manifest complete"
else bad "2,000 DOFs run: rc $rc, $(cat "$work/out" "$work/err")"; fi

# 3. more than 256 `set` entries, rows longer than 16 KiB
{
  echo "model: $SRC/tests/models/wide.lua"
  echo "sim: {duration: 0.01, fs: 100}"
  echo "set:"
  for i in $(seq 2 300); do printf '  label_%03d: v%03d%s\n' "$i" "$i" "$(printf 'y%.0s' $(seq 1 56))"; done
  echo "axes:"
  echo "  label_001: [a, 'b,c']"
} >"$work/wide.yaml"
"$HERTZ" sweep "$work/wide.yaml" --out "$work/wide" --jobs 2 >"$work/out" 2>"$work/err"
rc=$?
if [ $rc -eq 0 ] && [ "$(wc -l <"$work/wide/manifest.csv")" -eq 3 ] && "$PY" - "$work/wide" <<'PY'
import csv, sys, h5py
d = sys.argv[1]
lines = open(d + "/manifest.csv").read().split("\n")
assert len(lines) == 4 and lines[3] == "", len(lines)
assert all(len(l) > 16384 for l in lines[1:3]), [len(l) for l in lines]
rows = list(csv.DictReader(open(d + "/manifest.csv")))
assert [r["label_001"] for r in rows] == ["a", "b,c"], [r["label_001"] for r in rows]
for r in rows:
    assert r["status"] == "ok" and r["message"] == "", r["message"]
    assert r["label_300"] == "v300" + "y" * 56 and r["label_002"] == "v002" + "y" * 56
    assert r["nlabels"] == "300" and r["samples"] == "1"
    f = h5py.File(d + "/" + r["file"], "r")
    assert f.attrs["label_300"] == "v300" + "y" * 56, f.attrs["label_300"]
    assert f.attrs["label_001"] == r["label_001"]
PY
then ok "299 set entries + an axis: 2 cases, every manifest row one line of > 16 KiB, all 300 labels in the HDF5 attributes"
else bad "wide sweep: rc $rc, $(head -c 600 "$work/err")"; fi

# ... and `hertz run --from` a 300-parameter sidecar: 300 overrides, the same data
"$HERTZ" run "$SRC/tests/models/wide.lua" --t-end 0.05 --fs 100 --set label_300=zz --out "$work/w1.csv" -q 2>"$work/err"
(cd "$work" && "$HERTZ" run --from w1.csv.yaml --out w2.csv -q 2>>"$work/err")
rc=$?
if [ $rc -eq 0 ] && cmp -s "$work/w1.csv" "$work/w2.csv" && [ "$(grep -c '^  label_[0-9]*: [^{]' "$work/w2.csv.yaml")" -eq 300 ] &&
   grep -q '^  label_300: zz$' "$work/w2.csv.yaml"; then ok "run --from a sidecar of 301 parameters: the same data, label_300 kept"
else bad "run --from 301 parameters: rc $rc, $(cat "$work/err")"; fi

# ... sim.solver takes every integrator: erk runs without a Jacobian; another word is an error
printf 'model: %s\nsim: {duration: 0.05, fs: 1000, solver: erk}\naxes: {k: [1e4, 2e4]}\n' "$SRC/models/examples/two_mass.lua" >"$work/erk.yaml"
"$HERTZ" sweep "$work/erk.yaml" --out "$work/erk" >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 0 ] && [ "$(cut -d, -f9,12 "$work/erk/manifest.csv" | tail -n +2 | sort -u)" = "50,0" ]; then
  ok "sim.solver: erk runs both cases (50 samples, 0 Jacobians)"
else bad "erk sweep: rc $rc, $(cat "$work/err" "$work/erk/manifest.csv")"; fi
printf 'model: %s\nsim: {solver: rk4}\n' "$SRC/models/examples/two_mass.lua" >"$work/rk4.yaml"
"$HERTZ" sweep "$work/rk4.yaml" --dry-run >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(cat "$work/err")" = "hertz: error: $work/rk4.yaml:2:15: sim.solver must be cvode, ida or erk" ]; then
  ok "sim.solver: rk4 -> 'sim.solver must be cvode, ida or erk' at 2:15, exit 1"
else bad "rk4: rc $rc, $(cat "$work/err")"; fi

# 4. a sidecar with a list where model.file should be: error with file:line and key, exit 1
cp "$SRC/tests/sidecars/file_seq.yaml" "$work/seq.yaml"
(cd "$work" && "$HERTZ" run --from seq.yaml --out r.csv >"$work/out" 2>"$work/err")
rc=$?
want="hertz run: --from seq.yaml:1: model.file must be a value, got a list"
if [ $rc -eq 1 ] && [ "$(cat "$work/err")" = "$want" ] && [ ! -s "$work/out" ] &&
   [ -z "$(ls "$work" | grep '^r\.csv')" ]; then ok "run --from a sidecar with model.file: [] -> '$want', exit 1, nothing written"
else bad "run --from file_seq: rc $rc, '$(cat "$work/err")', $(ls "$work")"; fi

# 5. analyze: a run's sidecar whose metadata holds a list where a number is expected
"$HERTZ" run "$SRC/models/examples/two_mass.lua" --t-end 0.05 --out "$work/two.csv" -q 2>/dev/null
cat >"$work/two.csv.yaml" <<'EOF'
hertz: 0.1.0
model: {name: two_mass, file: two_mass.lua}
elements:
  k1:
    metadata:
      f_n: [1, 2]
EOF
"$HERTZ" analyze "$work/two.csv" --channel x2 >"$work/out" 2>"$work/err"
rc=$?
want="hertz: error: $work/two.csv.yaml:6: f_n must be a value or {value, unit}, got a list"
if [ $rc -eq 1 ] && [ "$(cat "$work/err")" = "$want" ] && [ ! -s "$work/out" ]; then ok "analyze with an ill-typed sidecar -> '${want#*yaml:}', exit 1"
else bad "analyze bad sidecar: rc $rc, '$(cat "$work/err")' wanted '$want'"; fi

# ... and a data file whose NPY header promises more than the file holds
"$HERTZ" analyze "$SRC/tests/runs/npy_truncated.npy" --channel t >"$work/out" 2>"$work/err"
rc=$?
want="hertz: error: $SRC/tests/runs/npy_truncated.npy: expected a 2-D float64 array ('<f8')"
if [ $rc -eq 3 ] && [ "$(cat "$work/err")" = "$want" ] && [ ! -s "$work/out" ]; then ok "analyze a truncated NPY file: '${want##*: }', exit 3"
else bad "truncated NPY: rc $rc, '$(cat "$work/err")'"; fi

# 6. tvms through the element table hook: the table's columns add up, the summary matches it
"$HERTZ" tvms "$SRC/models/examples/gear_pair.lua" --out "$work/tvms.csv" >"$work/out" 2>"$work/err"
rc=$?
if [ $rc -eq 0 ] && "$PY" - "$work/tvms.csv" "$work/out" <<'PY'
import sys, re, numpy as np
head = open(sys.argv[1]).readline().strip().split(",")
assert head[:4] == ["pinion_angle", "mesh_phase", "stiffness", "pairs"] and head[4:] == ["pair_%d" % (j + 1) for j in range(len(head) - 4)], head
t = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
out = open(sys.argv[2]).read()
n = int(re.search(r"table +(\d+) points", out).group(1))
eps = float(re.search(r"contact ratio +([\d.]+)", out).group(1))
dbl, sgl = map(float, re.search(r"double-pair ([\d.]+), single-pair ([\d.]+)", out).groups())
kmean, kmin, kmax = map(float, re.search(r"mean ([\d.e+]+) N/m, min ([\d.e+]+), max ([\d.e+]+)", out).groups())
assert t.shape[0] == n and t.shape[1] == len(head), t.shape
assert 1 < eps < 2 and abs(dbl - (eps - 1)) < 1e-4 and abs(dbl + sgl - 1) < 1e-4, (eps, dbl, sgl)
assert np.allclose(t[:, 2], t[:, 4:].sum(axis=1), rtol=1e-8)          # total = sum of the pairs
assert (t[:, 3] == (t[:, 4:] > 0).sum(axis=1)).all() and set(t[:, 3]) <= {1, 2}
assert abs(t[:, 2].min() - kmin) < 1e-3 * kmin and abs(t[:, 2].max() - kmax) < 1e-3 * kmax
assert ((t[:, 1] >= 0) & (t[:, 1] < 1)).all() and np.all(np.diff(t[:, 0]) > 0)
PY
then ok "tvms: $(grep -o 'table .*points' "$work/out"); total = sum of pairs, pairs in {1, 2}, min/max/contact ratio consistent"
else bad "tvms: rc $rc, $(cat "$work/err")"; fi
"$HERTZ" tvms "$SRC/models/examples/two_mass.lua" >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(cat "$work/err")" = "hertz: error: $SRC/models/examples/two_mass.lua has no gear_mesh" ]; then
  ok "tvms on a model without a mesh: 'has no gear_mesh', exit 1"
else bad "tvms without a mesh: rc $rc, $(cat "$work/err")"; fi

# 7. a parameter with a name of the longest length a model may give (128 bytes): its identity
#    component reads back, so the same sweep resumes; one byte more is refused at build
L=$(printf 'q%.0s' $(seq 1 128))
printf 'model "longname"\nparam{name = "%s", default = 1}\nlocal m = body{name = "m", dofs = {"x"}, mass = 1}\nspring{name = "s", a = m.x, k = 1e4, c = 2}\ninitial{dof = m.x, disp = 1e-3}\nchannel{name = "x", dof = m.x}\n' "$L" >"$work/long.lua"
printf 'model: long.lua\nsim: {duration: 0.01, fs: 1000}\naxes:\n  ? %s\n  : [1, 2]\n' "$L" >"$work/long.yaml"
"$HERTZ" sweep "$work/long.yaml" --out "$work/lds" >/dev/null 2>&1
"$HERTZ" sweep "$work/long.yaml" --out "$work/lds" >"$work/out" 2>"$work/err"
rc=$?
if [ $rc -eq 0 ] && grep -q "resuming, 2 cases already done" "$work/err" && grep -q " 2 skipped" "$work/out"; then
  ok "a 128-character parameter name: the sweep resumes into its folder"
else bad "long parameter name: rc $rc, $(cat "$work/err")"; fi
sed "s/$L/${L}q/" "$work/long.lua" >"$work/longer.lua"
sed "s/$L/${L}q/; s/long.lua/longer.lua/" "$work/long.yaml" >"$work/longer.yaml"
"$HERTZ" sweep "$work/longer.yaml" --out "$work/lds2" >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 1 ] && grep -q "129 bytes, the limit is 128" "$work/err" && [ ! -e "$work/lds2/manifest.csv" ]; then
  ok "a 129-character parameter name: refused at build, nothing written"
else bad "longer parameter name: rc $rc, $(cat "$work/err")"; fi

finish

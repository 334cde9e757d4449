#!/usr/bin/env bash
# Every shipped model (models/*.lua, models/examples/*.lua) makes a dataset: a tiny sweep of each
# (10 samples per case) over every choice of its first fault selector, whatever its parameters
# are called.  For each model: every case ok, no warning, the manifest's header is case, file,
# status, fault, then every declared parameter (under param.NAME when NAME is one of the
# dataset's own columns or attributes), each column once; every case's HDF5 attributes hold the
# same values, and the fault label is the selector's value (healthy for none).
#   usage: sweep_models_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$(realpath "$2")
PY=/usr/bin/python3            # Debian's python3 with python3-numpy and python3-h5py
. "$(dirname "$0")/test_lib.sh"

nmodel=0
for model in "$SRC"/models/*.lua "$SRC"/models/examples/*.lua; do
  name=${model#"$SRC"/}
  nmodel=$((nmodel + 1))
  "$HERTZ" params "$model" >"$work/params" 2>"$work/err" || { bad "$name: hertz params: $(cat "$work/err")"; continue; }
  # the first fault selector: a label parameter (defect, spall or fault in its name) whose
  # choices include none; the sweep runs every one of its choices
  axis=$("$PY" - "$work/params" <<'PY'
import re, sys
for line in open(sys.argv[1]).read().splitlines()[1:]:
    name = line.split()[0]
    m = re.search(r"\(([^()]*\|[^()]*)\)\s*$", line)
    if m and any(w in name for w in ("defect", "spall", "fault")) and "none" in m.group(1).split("|"):
        print("%s: [%s]" % (name, ", ".join(m.group(1).split("|"))))
        break
PY
)
  {
    echo "model: $model"
    echo "sim: {settle: 0, duration: 0.001, fs: 10000}"
    [ -n "$axis" ] && echo "axes: {$axis}"
  } >"$work/s.yaml"
  rm -rf "$work/ds"
  "$HERTZ" sweep "$work/s.yaml" --out "$work/ds" --jobs 2 >"$work/out" 2>"$work/err"
  rc=$?
  if [ $rc -eq 0 ] && ! grep -qi "warning" "$work/err" &&
     "$PY" - "$work/ds" "$work/params" "${axis%%:*}" >"$work/check" 2>&1 <<'PY'
import csv, sys, h5py
d, params, sel = sys.argv[1], sys.argv[2], sys.argv[3]
# the dataset's own names (docs/datasets.md 3): a parameter of one of these names is param.NAME
own = {"case", "file", "status", "fault", "samples", "steps", "rhs_evals", "jac_evals",
       "err_test_fails", "nonlin_conv_fails", "recoveries", "message", "model", "hertz", "fs", "t_start", "rtol",
       "snr_db", "measurement_noise_rms", "measurement_adc_bits"}
declared = [l.split()[0] for l in open(params).read().splitlines()[1:]]
col = {p: ("param." + p if p in own else p) for p in declared}
head = open(d + "/manifest.csv").readline().rstrip("\n").split(",")
assert head[:4] == ["case", "file", "status", "fault"], head
assert head[4:4 + len(declared)] == [col[p] for p in declared], (head, declared)
assert head[4 + len(declared):] == ["samples", "steps", "rhs_evals", "jac_evals",
                                    "err_test_fails", "nonlin_conv_fails", "recoveries", "message"], head
assert len(set(head)) == len(head), "a column twice: %s" % head
rows = list(csv.DictReader(open(d + "/manifest.csv")))
labels = []
for r in rows:
    assert r["status"] == "ok" and r["message"] == "" and r["samples"] == "10", r
    with h5py.File(d + "/" + r["file"], "r") as f:
        a = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        assert a["fault"] == r["fault"] and a["case"] == int(r["case"]), (a["fault"], r["fault"])
        assert a["fs"] == 10000 and f["t"].shape == (10,)
        for p in declared:
            v = a[col[p]]
            assert (str(v) == r[col[p]] if isinstance(v, str) else v == float(r[col[p]])), (p, v, r[col[p]])
    if sel:
        want = "healthy" if r[col[sel]] == "none" else r[col[sel]]
        assert r["fault"] == want, (r["fault"], want)
    labels.append(r["fault"])
print("%d cases (%s), %d parameters%s" % (len(rows), ", ".join(labels), len(declared),
      "; stored as param.NAME: " + ", ".join(p for p in declared if p in own) if any(p in own for p in declared) else ""))
PY
  then ok "$name: $(cat "$work/check")"
  else bad "$name: rc $rc, $(cat "$work/err" "$work/check" 2>/dev/null | tail -5)"; fi
done
[ $nmodel -ge 7 ] || bad "only $nmodel shipped models found"
finish

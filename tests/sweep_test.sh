#!/usr/bin/env bash
# hertz sweep: a dataset is complete and reads back in Python with the right labels and shapes;
# --jobs 1 and 2 give identical datasets; a shard split merged equals the whole; a killed sweep
# resumes to the same dataset; bad sweep files give line:column errors and write nothing.
#   usage: sweep_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$(realpath "$2")
S=$SRC/tests/sweeps
PY=/usr/bin/python3            # Debian's python3 with python3-numpy and python3-h5py
. "$(dirname "$0")/test_lib.sh"
same_dataset() { # DIR1 DIR2: every .h5 and manifest.csv byte-identical
  local d1=$1 d2=$2 n=0
  for f in "$d1"/*.h5 "$d1"/manifest.csv; do
    cmp -s "$f" "$d2/$(basename "$f")" || return 1
    n=$((n + 1))
  done
  [ "$(ls "$d1"/*.h5 | wc -l)" -eq "$(ls "$d2"/*.h5 | wc -l)" ] && [ $n -gt 1 ]
}

# 1. a 6-case sweep, read back with numpy/h5py
"$HERTZ" sweep "$S/small.yaml" --out "$work/a" --jobs 2 >/dev/null 2>"$work/err" || bad "small sweep failed: $(cat "$work/err")"
if "$PY" - "$work/a" <<'PY'
import csv, sys, h5py, numpy as np
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/manifest.csv")))
assert len(rows) == 6, "manifest has %d rows" % len(rows)
want = {"none": "healthy", "outer": "outer", "inner": "inner"}
speeds = set()
for r in rows:
    assert r["status"] == "ok", r
    f = h5py.File(d + "/" + r["file"], "r")
    assert f["sensor"].shape == (1000,) and f["t"].shape == (1000,), f["sensor"].shape
    assert f["sensor"].attrs["unit"] == "m/s^2"
    assert f.attrs["fault"] == want[r["defect"]] == r["fault"], (f.attrs["fault"], r["defect"])
    assert f.attrs["defect"] == r["defect"]
    assert abs(f.attrs["speed_rpm"] - float(r["speed_rpm"])) == 0
    assert 1200 <= f.attrs["speed_rpm"] <= 1800
    assert f.attrs["radial_load_N"] == 800 and f.attrs["snr_db"] == 30
    t = f["t"][:]
    assert abs(t[1] - t[0] - 1e-4) < 1e-12 and abs(t[0] - 0.05) < 1e-12
    x = f["sensor"][:]
    assert np.isfinite(x).all() and x.std() > 0
    speeds.add(r["speed_rpm"])
assert len(speeds) == 2, speeds
print("6 cases, labels", sorted({r["fault"] for r in rows}), "speeds", sorted(speeds))
PY
then ok "6-case dataset: manifest and HDF5 read back in Python with the right labels and shapes"; else bad "dataset read-back"; fi

# 2. --jobs 1 and --jobs 2 identical
"$HERTZ" sweep "$S/small.yaml" --out "$work/b" --jobs 1 >/dev/null 2>&1
if same_dataset "$work/a" "$work/b"; then ok "--jobs 1 and --jobs 2 datasets are bit-identical"; else bad "--jobs 1 vs 2 differ"; fi

# 3. shards merged equal the whole
"$HERTZ" sweep "$S/small.yaml" --out "$work/c" --shard 0/2 >/dev/null 2>&1
"$HERTZ" sweep "$S/small.yaml" --out "$work/c" --shard 1/2 >/dev/null 2>&1
"$HERTZ" sweep --merge "$work/c" >/dev/null 2>&1
if [ -f "$work/c/manifest.shard-0-of-2.csv" ] && same_dataset "$work/a" "$work/c"; then ok "shards 0/2 + 1/2, merged, equal the whole sweep"
else bad "shard merge differs"; fi

# 4. kill mid-way, resume: same dataset as an uninterrupted run, nothing duplicated or corrupt
"$HERTZ" sweep "$S/resume.yaml" --out "$work/full" --jobs 1 >/dev/null 2>&1
"$HERTZ" sweep "$S/resume.yaml" --out "$work/killed" --jobs 1 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do
  [ "$(ls "$work/killed"/*.rec 2>/dev/null | wc -l)" -ge 3 ] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
done_before=$(ls "$work/killed"/*.rec 2>/dev/null | wc -l)
[ -f "$work/killed/manifest.csv" ] && bad "a killed sweep wrote its manifest"
"$HERTZ" sweep "$S/resume.yaml" --out "$work/killed" --jobs 2 >"$work/out" 2>"$work/err"
if [ "$done_before" -ge 1 ] && [ "$done_before" -lt 8 ] && grep -q "resuming, $done_before cases already done" "$work/err" &&
   same_dataset "$work/full" "$work/killed" && ! ls "$work/killed"/*.tmp-* >/dev/null 2>&1; then
  ok "killed after $done_before of 8 cases (kill -9), resumed: identical to an uninterrupted run"
else bad "resume after kill: $done_before done before; $(cat "$work/err")"; fi

# ... and Ctrl-C (SIGINT) stops cleanly, exit 130, and resumes
"$HERTZ" sweep "$S/resume.yaml" --out "$work/int" --jobs 1 >/dev/null 2>"$work/err" &
pid=$!
for _ in $(seq 1 200); do
  [ "$(ls "$work/int"/*.rec 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.05
done
kill -INT $pid
wait $pid
rc=$?
"$HERTZ" sweep "$S/resume.yaml" --out "$work/int" --jobs 2 >/dev/null 2>&1
if [ $rc -eq 130 ] && grep -q "run the same command to resume" "$work/err" && same_dataset "$work/full" "$work/int"; then
  ok "SIGINT: exit 130 with a resume hint, resumed to the same dataset"
else bad "SIGINT: rc $rc, $(cat "$work/err")"; fi

# 5. MPI
if command -v mpirun >/dev/null && "$HERTZ" sweep --help | grep -q "mpirun"; then
  # OpenMPI keeps its allocations at exit: no leak check for this one command
  ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -n 2 "$HERTZ" sweep "$S/small.yaml" --out "$work/mpi" >/dev/null 2>"$work/err"
  if same_dataset "$work/a" "$work/mpi"; then ok "mpirun -n 2: same dataset"; else bad "mpirun: $(tail -3 "$work/err")"; fi
else
  echo "  skip mpirun: $(command -v mpirun >/dev/null && echo 'this hertz was built without MPI support' || echo 'MPI is not installed')"
fi

# 6. bad sweep files: line:column, the key, nothing written
expect() { # NAME FILE MESSAGE
  rm -rf "$work/bad"
  "$HERTZ" sweep "$S/bad/$2" --out "$work/bad" >/dev/null 2>"$work/err"
  rc=$?
  if [ $rc -ne 0 ] && grep -qF -- "$3" "$work/err" && [ ! -e "$work/bad" ]; then ok "$1 -> $(grep -m1 error "$work/err")"
  else bad "$1: rc $rc, '$(cat "$work/err")', wanted '$3'"; fi
}
expect "YAML syntax error" syntax.yaml "syntax.yaml:4:12: YAML syntax error: did not find expected ',' or ']'"
expect "unknown key" unknown_key.yaml "unknown_key.yaml:5:1: unknown key 'nosie' in the sweep file"
expect "unknown parameter" unknown_param.yaml "unknown_param.yaml:4:3: axes: the model declares no parameter 'speed'"
expect "range with step 0" step_zero.yaml "step_zero.yaml:3:28: axis 'defect_width_mm': range step is 0"
expect "impossible defect" impossible.yaml "case 1 (defect_width_mm=200) is impossible"

# 7. the sweep file's minimal form, verbatim (paths relative to the checkout)
if (cd "$SRC" && "$HERTZ" sweep tests/sweeps/minimal_form.yaml --dry-run 2>/dev/null) | grep -q "^18 cases, all valid$"; then
  ok "the minimal sweep form works: 18 cases (3 defects x 3 widths x 2 random speeds) all valid"
else bad "the minimal sweep form"; fi

# 8. a failing case is recorded with its error; the others run; exit status 2
"$HERTZ" sweep "$S/failing.yaml" --out "$work/fail" >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 2 ] && "$PY" - "$work/fail" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/manifest.csv")))
st = [r["status"] for r in rows]
assert st == ["ok", "failed", "ok"], st
assert "non-finite force" in rows[1]["message"] and rows[1]["file"] == "", rows[1]
PY
then ok "a failing case is recorded as failed with its error, the others complete (exit 2)"
else bad "failing case: rc $rc $(cat "$work/err")"; fi

# 9. parameters named like the dataset's own columns (fault, status, samples, message, case,
#    model, fs) are stored as param.NAME; a case whose solver fails keeps its true label
printf 'model: %s\naxes: {fault: [none, crack], c: [2.0, -2.0e4]}\n' "$SRC/tests/models/collide.lua" >"$work/col.yaml"
"$HERTZ" sweep "$work/col.yaml" --out "$work/col" --jobs 2 >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 2 ] && "$PY" - "$work/col" <<'PY'
import csv, sys, h5py
d = sys.argv[1]
head = open(d + "/manifest.csv").readline().strip()
assert head == ("case,file,status,fault,param.fault,param.status,param.samples,param.message,"
                "param.case,param.model,param.fs,spall,c,samples,steps,rhs_evals,jac_evals,"
                "err_test_fails,nonlin_conv_fails,recoveries,message"), head
rows = list(csv.DictReader(open(d + "/manifest.csv")))
got = [(r["case"], r["file"], r["status"], r["fault"], r["param.fault"], r["c"]) for r in rows]
assert got == [("0", "case_000000.h5", "ok", "healthy", "none", "2.0"),
               ("1", "", "failed", "healthy", "none", "-2.0e4"),
               ("2", "case_000002.h5", "ok", "crack", "crack", "2.0"),
               ("3", "", "failed", "crack", "crack", "-2.0e4")], got
assert rows[3]["message"].startswith("CVODE failed at t = "), rows[3]["message"]
assert [r["samples"] for r in rows] == ["50", "0", "50", "0"]
assert {r["param.samples"] for r in rows} == {"3"} and {r["param.message"] for r in rows} == {"hello, world"}
f = h5py.File(d + "/case_000002.h5", "r")
a = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
assert (a["fault"], a["param.fault"], a["case"], a["param.case"]) == ("crack", "crack", 2, 7), a
assert (a["fs"], a["param.fs"], a["model"], a["param.model"]) == (1000, 1.5, "collide", "m1"), a
assert (a["param.status"], a["param.samples"], a["param.message"]) == ("fine", 3, "hello, world"), a
PY
then ok "parameters named fault, status, samples, message, case, model, fs: stored as param.NAME; the failed crack case is labelled crack (exit 2)"
else bad "column names: rc $rc, $(cat "$work/err")"; fi

# ... and a model that also declares param.fault: refused at load, nothing written
printf 'model: %s\n' "$SRC/tests/models/collide_twice.lua" >"$work/col2.yaml"
"$HERTZ" sweep "$work/col2.yaml" --out "$work/col2" >/dev/null 2>"$work/err"
rc=$?
want="hertz: error: $work/col2.yaml: model: parameter 'fault' is stored as 'param.fault' in the dataset ('fault' is one of the dataset's own columns), and the model also declares a parameter 'param.fault': rename one of them"
if [ $rc -eq 1 ] && [ "$(cat "$work/err")" = "$want" ] && [ ! -e "$work/col2" ]; then ok "fault beside a declared param.fault: '${want#*model: }', exit 1, nothing written"
else bad "param.fault twice: rc $rc, '$(cat "$work/err")'"; fi

# 10. a folder holds one sweep: another sweep is refused, naming what differs; the same sweep
#     (written otherwise) resumes
cp "$SRC/models/examples/two_mass.lua" "$work/tm.lua"
printf 'model: tm.lua\nsim: {settle: 0.01, duration: 0.02, fs: 1000}\naxes: {k: [1e4, 2e4, 3e4]}\n' >"$work/ia.yaml"
printf 'model: tm.lua\nsim: {duration: 0.01, fs: 1000}\naxes: {k: [1e4, 4e4]}\n' >"$work/ib.yaml"
printf '# the same sweep\naxes:\n  k: [10000, 20000.0, 3e+4]\nsim: {fs: 1e3, duration: 0.02, settle: 0.01}\nmodel: tm.lua\n' >"$work/ia2.yaml"
"$HERTZ" sweep "$work/ia.yaml" --out "$work/id" --jobs 1 >/dev/null 2>&1
cp "$work/id/manifest.csv" "$work/id.manifest"
"$HERTZ" sweep "$work/ib.yaml" --out "$work/id" --jobs 1 >/dev/null 2>"$work/err"
rc=$?
want="hertz: error: $work/id holds the dataset of another sweep, so this one cannot resume there: axes.k is [10000, 20000, 30000] there, [10000, 40000] in this sweep; sim.settle is 0.01 there, model default in this sweep; and sim.duration differs; write this sweep to another folder"
if [ $rc -eq 1 ] && [ "$(grep '^hertz: error' "$work/err")" = "$want" ] && cmp -s "$work/id/manifest.csv" "$work/id.manifest" &&
   [ "$(ls "$work/id"/*.rec | wc -l)" -eq 3 ]; then ok "another sweep into the folder: refused, naming axes.k, sim.settle and sim.duration; the dataset unchanged"
else bad "another sweep: rc $rc, '$(cat "$work/err")'"; fi
"$HERTZ" sweep "$work/ia2.yaml" --out "$work/id" --jobs 1 >"$work/out" 2>"$work/err"
rc=$?
if [ $rc -eq 0 ] && grep -q "resuming, 3 cases already done" "$work/err" && grep -q " 0 cases run in .* 3 skipped" "$work/out"; then
  ok "the same sweep reformatted (comments, key order, 1e4 = 10000): resumes, 3 cases already done"
else bad "same sweep reformatted: rc $rc, $(cat "$work/out" "$work/err")"; fi

# ... the model file edited since: refused, with both SHA-256s
old=$(sha256sum "$work/tm.lua" | cut -d' ' -f1)
echo "-- an edit" >>"$work/tm.lua"
new=$(sha256sum "$work/tm.lua" | cut -d' ' -f1)
size=$(stat -c %s "$work/tm.lua")
"$HERTZ" sweep "$work/ia.yaml" --out "$work/id" --jobs 1 >/dev/null 2>"$work/err"
rc=$?
want="hertz: error: $work/id holds the dataset of another sweep, so this one cannot resume there: model is sha256 $old (tm.lua, $((size - 11)) bytes) there, sha256 $new (tm.lua, $size bytes) in this sweep; write this sweep to another folder"
if [ $rc -eq 1 ] && [ "$(grep '^hertz: error' "$work/err")" = "$want" ]; then ok "the model edited since: refused with both SHA-256s (sha256sum's)"
else bad "model edited: rc $rc, '$(cat "$work/err")', wanted '$want'"; fi
# ... and --merge of the folder sees it too
"$HERTZ" sweep --merge "$work/id" >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 1 ] && grep -qF "$work/id: its cases were run by another sweep than its sweep.yaml and its model give now (the model file changed?), so they cannot be merged: model is sha256 $old" "$work/err"; then
  ok "--merge after the model changed: refused"
else bad "merge after model edit: rc $rc, '$(cat "$work/err")'"; fi
cp "$SRC/models/examples/two_mass.lua" "$work/tm.lua"

# ... a folder from an earlier hertz (no identity): the same sweep file resumes and gains the
#     identity; another is refused
sed -i '/^identity:/,$d' "$work/id/dataset.yaml"
"$HERTZ" sweep "$work/ib.yaml" --out "$work/id" --jobs 1 >/dev/null 2>"$work/err"
rc=$?
want="hertz: error: $work/id holds a dataset without a sweep identity (made by an earlier hertz) whose sweep.yaml differs from this sweep, so this one cannot resume there; write this sweep to another folder"
if [ $rc -eq 1 ] && [ "$(grep '^hertz: error' "$work/err")" = "$want" ]; then ok "a folder without identity, another sweep: refused"
else bad "no identity, other sweep: rc $rc, '$(cat "$work/err")'"; fi
"$HERTZ" sweep "$work/ia.yaml" --out "$work/id" --jobs 1 >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 0 ] && grep -q "resuming, 3 cases already done" "$work/err" && grep -q "^identity: [0-9a-f]\{64\}$" "$work/id/dataset.yaml"; then
  ok "a folder without identity, the same sweep file: resumes and gains the identity"
else bad "no identity, same sweep: rc $rc, '$(cat "$work/err")'"; fi

# ... case records without dataset.yaml: refused; a record that names another file: refused
mkdir -p "$work/norec" && cp "$work/id/case_000000.rec" "$work/norec/"
"$HERTZ" sweep "$work/ia.yaml" --out "$work/norec" --jobs 1 >/dev/null 2>"$work/err"
rc=$?
if [ $rc -eq 1 ] && [ "$(grep '^hertz: error' "$work/err")" = "hertz: error: $work/norec holds case records but no dataset.yaml: they cannot be told to be this sweep's; write this sweep to another folder" ]; then
  ok "case records without dataset.yaml: refused"
else bad "records without dataset.yaml: rc $rc, '$(cat "$work/err")'"; fi
sed -i '1s#^1,case_000001.h5,#1,../../../etc/passwd,#' "$work/id/case_000001.rec"
"$HERTZ" sweep --merge "$work/id" >/dev/null 2>"$work/err"
rc=$?
want="hertz: error: $work/id/case_000001.rec: not the record of case 1 (its row must start with '1,case_000001.h5,ok,' or '1,,failed,'): the folder was edited"
if [ $rc -eq 1 ] && [ "$(grep '^hertz: error' "$work/err")" = "$want" ] && cmp -s "$work/id/manifest.csv" "$work/id.manifest"; then
  ok "a record naming ../../../etc/passwd: --merge refuses it, the manifest unchanged"
else bad "foreign record: rc $rc, '$(cat "$work/err")'"; fi

# ... a dataset.yaml larger than the limit for files read back: refused before it is parsed
head -c 1100000 /dev/zero | tr '\0' '#' >>"$work/id/dataset.yaml"
HERTZ_MAX_DATA_MB=1 "$HERTZ" sweep "$work/ia.yaml" --out "$work/id" --jobs 1 >/dev/null 2>"$work/err"
rc=$?
size=$(stat -c %s "$work/id/dataset.yaml")
want="hertz: error: $work/id/dataset.yaml: $size bytes, above the limit of 1 MiB for a file read back (raise it with HERTZ_MAX_DATA_MB)"
if [ $rc -eq 1 ] && [ "$(grep '^hertz: error' "$work/err")" = "$want" ]; then ok "a 1.1 MB dataset.yaml under HERTZ_MAX_DATA_MB=1: refused, naming the limit"
else bad "big dataset.yaml: rc $rc, '$(cat "$work/err")'"; fi

finish

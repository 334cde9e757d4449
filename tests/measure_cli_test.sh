#!/bin/bash
# hertz run's measurement chain (physics.md 12.6): --noise-rms on the sensor channel only, seeded
# (same seed, same file; another seed, another file), its RMS, --adc-* steps, --seed as the
# model's slip seed, and the errors.
set -euo pipefail
HERTZ=$1
ROOT=$2
PY=/usr/bin/python3
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
rig=$ROOT/models/bearing_rig.lua
run() { "$HERTZ" run "$rig" --t-end 0.2 --quiet "$@"; }
run --out "$d/clean.csv"
run --noise-rms 0.5 --seed 3 --out "$d/a.csv"
run --noise-rms 0.5 --seed 3 --out "$d/b.csv"
run --noise-rms 0.5 --seed 4 --out "$d/c.csv"
run --noise-rms 0.5 --seed 3 --adc-bits 12 --adc-range 200 --out "$d/q.csv"
cmp "$d/a.csv" "$d/b.csv" || { echo "FAIL: the same seed gave different files"; exit 1; }
if cmp -s "$d/a.csv" "$d/c.csv"; then echo "FAIL: another seed gave the same file"; exit 1; fi
"$PY" - "$d" <<'PYCODE'
import sys, numpy as np
d = sys.argv[1]
load = lambda f: np.genfromtxt(f"{d}/{f}", delimiter=",", names=True)
c, a, q = load("clean.csv"), load("a.csv"), load("q.csv")
n = a["sensor"] - c["sensor"]
rms = np.sqrt(np.mean(n ** 2))
# 4000 samples: the RMS estimate's relative standard deviation is 1/sqrt(2n) = 1.1 %
assert abs(rms / 0.5 - 1) < 0.045, rms
for ch in ("housing_x_acc", "test_fy", "shaft_speed"):
    assert np.array_equal(a[ch], c[ch]), ch
step = 200 / 2 ** 12
k = q["sensor"] / step
assert np.allclose(k, np.round(k), atol=1e-9), "not on the ADC's steps"
assert np.max(np.abs(q["sensor"] - a["sensor"])) <= step / 2 + 1e-12
print(f"  --  hertz run --noise-rms 0.5: noise RMS {rms:.4f} on sensor only; 12-bit ADC step {step:.6g}")
PYCODE
# --seed is the model's slip seed too
run --set slip=0.02 --set defect=outer --seed 5 --out "$d/s5.csv"
grep -q "^  seed: 5$" "$d/s5.csv.yaml" || { echo "FAIL: --seed 5 not the model's seed"; exit 1; }
# errors
set +e
msg=$(run --noise-rms 0.1 --noise-channel nope --out "$d/x.csv" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && [[ $msg == *"--noise-channel: the model has no channel 'nope'"* ]] || { echo "FAIL: rc $rc: $msg"; exit 1; }
set +e
msg=$(run --adc-bits 40 --out "$d/x.csv" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && [[ $msg == *"--adc-bits expects a whole number from 1 to 32, got '40'"* ]] || { echo "FAIL: rc $rc: $msg"; exit 1; }
set +e
msg=$(run --adc-bits 12 --out "$d/x.csv" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && [[ $msg == *"ADC range must be > 0"* ]] || { echo "FAIL: rc $rc: $msg"; exit 1; }
echo "measure cli: ok"

#!/usr/bin/env bash
# Reproduces the paper's six results (physics.md section 6) with the reference model and writes
# runs, analyses, figures and a numbers table into out/validation/.  docs/validation.md quotes it.
#   scripts/validate.sh [BUILD_DIR]        (about 2 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
H="$(pwd)/$build/hertz"
G=models/gearbox_24dof.lua
out=${HERTZ_OUT:-out/validation}
mkdir -p "$out"
jobs=$(nproc)

# name|--set arguments
cases=(
  "healthy|"
  "outer|--set defect=outer"
  "inner|--set defect=inner"
  "outer_w0.2|--set defect=outer --set defect_width_mm=0.2"
  "outer_w0.6|--set defect=outer --set defect_width_mm=0.6"
  "outer_w1.0|--set defect=outer --set defect_width_mm=1.0"
  "inner_w0.2|--set defect=inner --set defect_width_mm=0.2"
  "inner_w0.6|--set defect=inner --set defect_width_mm=0.6"
  "inner_w1.0|--set defect=inner --set defect_width_mm=1.0"
  "outer_T35|--set defect=outer --set load_Nm=35"
  "outer_T50|--set defect=outer --set load_Nm=50"
  "outer_T70|--set defect=outer --set load_Nm=70"
  "inner_T70|--set defect=inner --set load_Nm=70"
  "healthy_T70|--set load_Nm=70"
  "outer_1000|--set defect=outer --set speed_rpm=1000"
  "outer_2000|--set defect=outer --set speed_rpm=2000"
  "inner_1000|--set defect=inner --set speed_rpm=1000"
  "inner_2000|--set defect=inner --set speed_rpm=2000"
  "healthy_1000|--set speed_rpm=1000"
  "healthy_2000|--set speed_rpm=2000"
  "spall|--set spall=true"
  "spall_w5|--set spall=true --set spall_width_mm=5"
  "spall_w10|--set spall=true --set spall_width_mm=10"
  "combined|--set defect=inner --set defect_width_mm=0.2 --set spall=true"
  "combined_w5|--set defect=inner --set defect_width_mm=0.2 --set spall=true --set spall_width_mm=5"
  "combined_w10|--set defect=inner --set defect_width_mm=0.2 --set spall=true --set spall_width_mm=10"
)
echo "validate: ${#cases[@]} runs of $G on $jobs cores..."
start=$(date +%s)
printf '%s\n' "${cases[@]}" | xargs -P "$jobs" -I{} bash -c '
  name=${1%%|*}; args=${1#*|}
  [ -f "'"$out"'/$name.npy" ] || "'"$H"'" run "'"$G"'" $args --out "'"$out"'/$name.npy" -q 2>"'"$out"'/$name.log"' _ {}
echo "validate: runs done in $(( $(date +%s) - start )) s"

P() { "$H" plot "$@" >/dev/null; }
P "$out/outer.npy" "$out/healthy.npy" --channel sensor --out "$out/fig4_outer.png" --tmax 0.1
P "$out/inner.npy" "$out/healthy.npy" --channel sensor --out "$out/fig5_inner.png" --tmax 0.1
P "$out"/outer_w*.npy "$out/outer.npy" --channel sensor --out "$out/fig6_outer_width.png" --trend defect_width_mm --at bearing1.BPFO
P "$out"/inner_w*.npy "$out/inner.npy" --channel sensor --out "$out/fig6_inner_width.png" --trend defect_width_mm --at bearing1.BPFI
P "$out/outer.npy" "$out"/outer_T*.npy --channel sensor --out "$out/fig7_outer_load.png" --trend load_Nm --at bearing1.BPFO
P "$out/outer_1000.npy" "$out/outer.npy" "$out/outer_2000.npy" --channel sensor --out "$out/fig8_outer_speed.png" --trend speed_rpm --at bearing1.BPFO
P "$out/combined.npy" "$out/inner_w0.2.npy" --channel sensor --out "$out/fig10_combined.png" --tmax 0.1
P "$out/combined_w5.npy" "$out/inner_w0.2.npy" --channel sensor --out "$out/fig10_combined_w5.png" --tmax 0.1

# the numbers: RMS, kurtosis, envelope amplitudes at fr, BPFO, BPFI (bearing 1) for every run
table="$out/numbers.txt"
printf '%-14s %9s %9s %9s %11s %11s %11s %11s\n' case rms kurtosis crest env_fr env_BPFO env_BPFI env_2BPFO >"$table"
for c in "${cases[@]}"; do
  name=${c%%|*}
  "$H" analyze "$out/$name.npy" --channel sensor --json >"$out/$name.json"
  python3 - "$out/$name.json" "$name" >>"$table" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
amp = {(c["element"], c["name"], c["harmonic"]): c["amplitude"] for c in d["characteristic"]}
s = d["stats"]
print("%-14s %9.4g %9.4g %9.4g %11.4g %11.4g %11.4g %11.4g" % (sys.argv[2], s["rms"], s["kurtosis"], s["crest"],
      amp[("bearing1", "fr", 1)], amp[("bearing1", "BPFO", 1)], amp[("bearing1", "BPFI", 1)], amp[("bearing1", "BPFO", 2)]))
PY
done
cat "$table"
echo "validate: figures and numbers in $out/ ($(( $(date +%s) - start )) s)"

#!/usr/bin/env bash
# `make run`: the reference gearbox (models/gearbox_24dof.lua), healthy and with an outer-race
# defect on bearing 1, analysed and plotted into one folder, with a summary table.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
H="$build/hertz"
out=${HERTZ_OUT:-out/reference}
mkdir -p "$out"
start=$(date +%s)

echo "hertz: running models/gearbox_24dof.lua, healthy and outer-race defect (1 s after 0.2 s settling)..."
"$H" run models/gearbox_24dof.lua --out "$out/healthy.csv" 2>"$out/healthy.log" >"$out/healthy_run.txt" &
p1=$!
"$H" run models/gearbox_24dof.lua --set defect=outer --out "$out/outer.csv" 2>"$out/outer.log" >"$out/outer_run.txt" &
p2=$!
wait $p1 || { cat "$out/healthy.log"; exit 1; }
wait $p2 || { cat "$out/outer.log"; exit 1; }

"$H" freqs models/gearbox_24dof.lua 2>/dev/null >"$out/frequencies.txt"
for c in healthy outer; do
  "$H" analyze "$out/$c.csv" --channel sensor >"$out/${c}_analysis.txt"
  "$H" analyze "$out/$c.csv" --channel sensor --json >"$out/${c}_analysis.json"
done
"$H" plot "$out/outer.csv" "$out/healthy.csv" --channel sensor --out "$out/outer_vs_healthy.png" --tmax 0.1 >/dev/null
"$H" plot "$out/healthy.csv" --channel sensor --out "$out/healthy.png" --tmax 0.05 --fmax 1200 --marks GMF,fr,f_gear,BPFO >/dev/null
"$H" plot "$out/outer.csv" --channel sensor --out "$out/outer.png" --tmax 0.1 >/dev/null
"$H" compare "$out/healthy.csv" "$out/outer.csv" --channel sensor >"$out/summary.txt"

echo
echo "characteristic frequencies (Hz) at 1500 rpm:"
cat "$out/frequencies.txt"
echo
echo "healthy vs outer-race defect on bearing 1 (sensor: housing 1, y, m/s^2):"
grep -vE "bearing[234]\." "$out/summary.txt"
echo
for c in healthy outer; do echo "$c: $(cat "$out/${c}_run.txt")"; done
echo
echo "outputs in $out/: healthy.csv, outer.csv (+ .yaml sidecars), *_analysis.txt/json, summary.txt,"
echo "  figures outer_vs_healthy.png, outer.png, healthy.png   ($(( $(date +%s) - start )) s)"

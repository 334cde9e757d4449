#!/usr/bin/env bash
# Regenerates the figures in docs/figures/ (stiffness curves, bearing rig, validation).
#   scripts/docs_figures.sh [BUILD_DIR]     (runs scripts/validate.sh first if needed)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
H="$(pwd)/$build/hertz"
fig=docs/figures
tmp=out/figures
mkdir -p "$fig" "$tmp"

# gear mesh stiffness: healthy, the paper's full-width spall, and milder spalls
P=models/examples/gear_pair.lua
"$H" tvms $P --out $tmp/tvms_healthy.csv >/dev/null 2>&1
"$H" tvms $P --set spall=true --out $tmp/tvms_spall25.csv >/dev/null 2>&1
"$H" tvms $P --set spall=true --set spall_width_mm=10 --out $tmp/tvms_spall10.csv >/dev/null 2>&1
"$H" tvms $P --set spall=true --set spall_width_mm=5 --set spall_length_mm=1 --out $tmp/tvms_spall5.csv >/dev/null 2>&1
gnuplot <<GP
set terminal pngcairo size 1100,700 font 'sans,10'
set output '$fig/tvms.png'
set datafile separator ','
set multiplot layout 2,1
set grid
set xlabel 'pinion angle (deg)'
set ylabel 'mesh stiffness (N/m)'
set title 'seed gear pair (23/84, m = 1.5 mm, W = 25 mm): time-varying mesh stiffness'
plot [0:360] '$tmp/tvms_healthy.csv' every ::1 u (\$1*180/pi):3 w l lw 1 t 'healthy', \
     '$tmp/tvms_spall25.csv' every ::1 u (\$1*180/pi):3 w l lw 1 t 'spall 25 x 1 x 2 mm (paper, Table 7)'
set title 'around the spalled tooth (pinion tooth 1 is in mesh from 0 to 26.8 deg)'
plot [0:50] '$tmp/tvms_healthy.csv' every ::1 u (\$1*180/pi):3 w l lw 2 t 'healthy', \
     '$tmp/tvms_spall5.csv' every ::1 u (\$1*180/pi):3 w l t 'spall 5 x 1 x 1 mm', \
     '$tmp/tvms_spall10.csv' every ::1 u (\$1*180/pi):3 w l t 'spall 10 x 1 x 2 mm', \
     '$tmp/tvms_spall25.csv' every ::1 u (\$1*180/pi):3 w l t 'spall 25 x 1 x 2 mm', \
     '$tmp/tvms_healthy.csv' every ::1 u (\$1*180/pi):5 w l dt 2 t 'one healthy pair'
unset multiplot
GP

# bearing rig: outer- and inner-race defects against the healthy rig (band around the housing modes)
R=models/bearing_rig.lua
for d in none outer inner ball; do
  "$H" run $R --set defect=$d --out $tmp/rig_$d.npy -q 2>/dev/null
done
"$H" plot $tmp/rig_outer.npy $tmp/rig_none.npy --channel sensor --band 500:8000 --tmax 0.1 --out $fig/bearing_rig_outer.png >/dev/null
"$H" plot $tmp/rig_inner.npy $tmp/rig_none.npy --channel sensor --band 500:8000 --tmax 0.1 --out $fig/bearing_rig_inner.png >/dev/null
"$H" plot $tmp/rig_ball.npy $tmp/rig_none.npy --channel sensor --band 500:8000 --tmax 0.1 --out $fig/bearing_rig_ball.png >/dev/null

# the paper's figures from the validation runs
[ -f out/validation/numbers.txt ] || scripts/validate.sh "$build"
cp out/validation/fig*.png "$fig/"
echo "figures in $fig/"

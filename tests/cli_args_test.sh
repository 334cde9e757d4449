#!/usr/bin/env bash
# Every numeric flag of every command refuses what is not a number of its kind (a fraction where
# a count is due, NaN, infinities, empty, overflow, trailing text, a sign or a range it does not
# take), with one line naming the command, the flag, what it takes and what it got, and exit 1.
#   usage: cli_args_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$(realpath "$2")
. "$(dirname "$0")/test_lib.sh"
T=$SRC/models/examples/two_mass.lua
cd "$work" || exit 1

# refuse CMD FLAG WHAT VALUE -- ARGS...: `hertz ARGS FLAG VALUE` exits 1 with exactly the line
# "hertz CMD: FLAG expects WHAT, got 'VALUE'" and writes nothing
refuse() {
  local cmd=$1 flag=$2 what=$3 value=$4
  shift 5
  local want="hertz $cmd: $flag expects $what, got '$value'"
  "$HERTZ" "$@" "$flag" "$value" >out.txt 2>err.txt
  local rc=$?
  if [ "$rc" -eq 1 ] && [ "$(cat err.txt)" = "$want" ] && [ ! -s out.txt ]; then
    ok "$cmd $flag '$value'"
  else
    bad "$cmd $flag '$value': exit $rc, stderr '$(head -c 300 err.txt)' (want '$want')"
  fi
}

JUNK=("" "nan" "NaN" "inf" "-inf" "1e400" "-1e400" "5x" " 3" "3 " "0x10" "1,5" "--" "1e" "e3")
# count CMD FLAG LO HI -- ARGS: a whole number LO..HI (HI "" for no upper bound)
count() {
  local cmd=$1 flag=$2 lo=$3 hi=$4
  shift 5
  local what="a whole number from $lo to $hi" vals=("${JUNK[@]}" "2.5" "$lo.5" "$((lo - 1))" "1e30")
  [ -z "$hi" ] && what="a whole number >= $lo"
  [ -n "$hi" ] && vals+=("$((hi + 1))")
  for v in "${vals[@]}"; do refuse "$cmd" "$flag" "$what" "$v" -- "$@"; done
}
# real CMD FLAG WHAT BAD... -- ARGS: a number; BAD are further values out of its range
real() {
  local cmd=$1 flag=$2 what=$3
  shift 3
  local extra=()
  while [ "$1" != "--" ]; do extra+=("$1"); shift; done
  shift
  for v in "${JUNK[@]}" "${extra[@]}"; do refuse "$cmd" "$flag" "$what" "$v" -- "$@"; done
}
# band CMD FLAG FORM -- ARGS: LO:HI with 0 <= LO < HI
band() {
  local cmd=$1 flag=$2 form=$3
  shift 4
  local a=${form%%:*} b=${form##*:}
  for v in "" "1" "1:2:3" "2:1" "1:1" "-1:5" "nan:5" "1:inf" "1:2x" ":5" "5:" "1:1e400" "1.5:2.5:" " 1:2"; do
    refuse "$cmd" "$flag" "$form with 0 <= $a < $b (Hz)" "$v" -- "$@"
  done
}

count run --max-steps 1 "" -- run "$T"
count run --seed 0 "" -- run "$T"
count run --adc-bits 1 32 -- run "$T"
for f in --t-end --settle --fs --rtol; do real run $f "a finite number" -- run "$T"; done
for f in --noise-rms --adc-range; do real run $f "a number >= 0" -1 -1e-300 -- run "$T"; done
real check --at "a number >= 0" -1 -- check "$T"
real check --tol "a number > 0" 0 -1 -- check "$T"
band analyze --band LO:HI -- analyze x.csv --channel x1
count analyze --harmonics 1 1000 -- analyze x.csv --channel x1
band compare --band LO:HI -- compare a.csv b.csv
count plot --harmonic 1 1000 -- plot x.csv --channel x1 --out f.png
real plot --fmax "a number > 0" 0 -1 -- plot x.csv --channel x1 --out f.png
real plot --tmax "a number > 0" 0 -1 -- plot x.csv --channel x1 --out f.png
band plot --band LO:HI -- plot x.csv --channel x1 --out f.png
count sweep --jobs 1 4096 -- sweep x.yaml
for cmd in static modes frf campbell; do
  pre=("$cmd" "$T")
  [ "$cmd" = frf ] && pre+=(--input m1.x --output m2.x)
  [ "$cmd" = campbell ] && pre+=(--param k --range 1e4:2e4:3)
  count "$cmd" --samples 1 1000000 -- "${pre[@]}"
  real "$cmd" --mesh-angle "a number from -360000000 to 360000000" 1e20 -4e8 -- "${pre[@]}"
done
count modes --count 1 1000000 -- modes "$T"
real modes --cluster-tol "a number from 0 to 0.5" -1 0.6 -- modes "$T"
for cmd in modes frf; do
  pre=("$cmd" "$T")
  [ "$cmd" = frf ] && pre+=(--input m1.x --output m2.x)
  for v in "${JUNK[@]}" -1 stat; do refuse "$cmd" --at "static or a time >= 0 (s)" "$v" -- "${pre[@]}"; done
done
band frf --range A:B -- frf "$T" --input m1.x --output m2.x
count frf --points 2 1000000 -- frf "$T" --input m1.x --output m2.x
C=(campbell "$T" --param k)
for v in "" "1:2" "1:2:3:4" "1:2:2.5" "1:1:3" "1:2:1" "1:2:2001" "nan:2:3" "1:inf:3" "1:2:" "1:2:3x" "1e400:2:3"; do
  refuse campbell --range "A:B:N with A != B and N a whole number from 2 to 2000" "$v" -- "${C[@]}"
done
C+=(--range 1e4:2e4:3)
count campbell --count 1 1000 -- "${C[@]}"
count campbell --harmonics 1 1000 -- "${C[@]}"
real campbell --fmax "a number > 0" 0 -1 -- "${C[@]}"
band campbell --band LO:HI -- "${C[@]}"
for v in "" "," "GMF,,BPFO" "GMF," "GMF;BPFO" "GMF BPFO" "'x'"; do
  refuse campbell --orders "comma-separated names (letters, digits, '_', '.')" "$v" -- "${C[@]}"
  refuse plot --marks "comma-separated names (letters, digits, '_', '.')" "$v" -- plot x.csv --channel x1 --out f.png
done
for v in "" "1/1" "2/1" "-1/2" "0.5/2" "0/0" "0/2.5" "0/2x" "0" "1/2/3" "nan/2" "0/1e400"; do
  refuse sweep --shard "I/N with whole numbers 0 <= I < N" "$v" -- sweep x.yaml
done

# --atol's value is after KIND=: the same parser
"$HERTZ" run "$T" --atol displacement=2e-9x >out.txt 2>err.txt
[ $? -eq 1 ] && grep -qxF "hertz run: --atol expects a finite number, got '2e-9x'" err.txt &&
  ok "run --atol displacement=2e-9x" || bad "run --atol displacement=2e-9x: $(cat err.txt)"

# an --orders key no element reports is an error listing the keys it has
"$HERTZ" campbell "$SRC/models/gearbox_24dof.lua" --param speed_rpm --range 1000:2000:3 --orders GMF,NOPE \
  --out c.csv >out.txt 2>err.txt
[ $? -eq 1 ] && grep -qF "hertz campbell: --orders: no element of the model reports 'NOPE' (it has: " err.txt &&
  [ ! -e c.csv ] && ok "campbell --orders NOPE: refused, nothing written" || bad "--orders NOPE: $(cat err.txt)"

# an index parameter (param{integer = true}) refuses a fraction, from --set and from a Campbell sweep
G=$SRC/models/gearbox_24dof.lua
"$HERTZ" params "$G" --set defect_bearing=2.5 >out.txt 2>err.txt
[ $? -eq 1 ] && grep -qxF "hertz: error: $G:41: param 'defect_bearing' expects a whole number, got '2.5'" err.txt &&
  ok "--set defect_bearing=2.5 refused" || bad "--set defect_bearing=2.5: $(cat err.txt)"
"$HERTZ" campbell "$G" --param defect_bearing --range 1:4:5 --out c.csv >out.txt 2>err.txt
[ $? -ne 0 ] && grep -qF "param 'defect_bearing' expects a whole number, got '1.75'" err.txt &&
  ok "campbell over defect_bearing 1:4:5 refuses 1.75" || bad "campbell defect_bearing 1:4:5: $(cat err.txt)"
"$HERTZ" params "$G" --set defect_bearing=3 --set spall_width_mm=2.5 >out.txt 2>err.txt &&
  grep -q "^defect_bearing  *3 " out.txt && ok "--set defect_bearing=3 taken" || bad "defect_bearing=3: $(cat err.txt)"

# what they take is still taken: whole numbers in exponent form, signs, decimals
"$HERTZ" modes "$T" --count 1e0 --samples 2.0 --cluster-tol 1e-6 --mesh-angle -7.5 --at static >out.txt 2>err.txt &&
  [ "$(grep -c 'Hz' out.txt)" -ge 1 ] && ok "modes --count 1e0 --samples 2.0 --mesh-angle -7.5 accepted" ||
  bad "modes with good numbers: $(cat err.txt)"
"$HERTZ" frf "$T" --input m1.x --output m2.x --range 0:1e3 --points 3 --out f.csv >out.txt 2>err.txt &&
  [ "$(wc -l <f.csv)" -eq 4 ] && ok "frf --range 0:1e3 --points 3: 3 rows" || bad "frf good numbers: $(cat err.txt)"
finish

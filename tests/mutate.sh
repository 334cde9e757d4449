#!/usr/bin/env bash
# Mutation testing: applies each mutant (one sed edit to the analysis, dataset or element code),
# rebuilds, runs the tests that should notice, and reports which mutants survive.  A surviving
# mutant is a behaviour no test pins down.  Not part of `make test` (it rebuilds ~25 times).
#   usage: tests/mutate.sh [BUILD_DIR]      (default: build; restored and rebuilt at the end)
#   MUTATE_ONLY=REGEX tests/mutate.sh       runs only the mutants whose description matches
set -u
cd "$(dirname "$0")/.."
build=${1:-build}
[ -f "$build/CMakeCache.txt" ] || scripts/setup.sh "$build" >/dev/null

# FILE @ sed expression (ERE) @ ctest regex of the tests that should kill it @ what it breaks
MUTANTS=$(cat <<'EOF'
engine/analysis/analysis.c@s/0\.5 - 0\.5 \* cos/0.54 - 0.46 * cos/@test_analysis@Hann window -> Hamming
engine/analysis/analysis.c@s/\? a : 2 \* a;/? a : a;/@test_analysis@single-sided spectrum not doubled
engine/analysis/analysis.c@s/double g = keep \? 2\.0/double g = keep ? 1.0/@test_analysis@analytic signal not doubled
engine/analysis/analysis.c@s/f >= lo && f <= hi;/f >= lo;/@test_analysis@envelope band without its upper edge
engine/analysis/analysis.c@s/env\[i\] -= mean;/env[i] -= 0;/@test_analysis@envelope mean kept
engine/analysis/analysis.c@s/out->df = fs \/ \(double\)n;/out->df = fs \/ (double)(n - 1);/@test_analysis@bin width fs/(n-1)
engine/analysis/analysis.c@s/m4 \/ \(m2 \* m2\)/m4 \/ m2/@test_analysis@kurtosis not normalised
engine/analysis/analysis.c@s/k <= c \+ tol;/k < c + tol;/@test_analysis@peak search one bin short
engine/analysis/analysis.c@s/long kk = k <= n \/ 2 \? k : n - k;/long kk = k;/@test_analysis@band limit drops the negative frequencies
engine/analysis/analysis.c@s/peak = fmax\(peak, fabs\(d\)\);/peak = fmax(peak, d);/@test_analysis@peak ignores negative excursions
engine/dataset/sweep.c@s/\(double\)i \/ \(double\)\(n - 1\)/(double)i \/ (double)n/@sweep|test_sweep_axes@linspace misses its end point
engine/dataset/sweep.c@s/i <= \(long\)steps;/i < (long)steps;/@sweep|test_sweep_axes@range drops its stop value
engine/dataset/sweep.c@s/cos\(2\.0 \* M_PI \* v\)/sin(2.0 * M_PI * v)/@sweep|test_sweep_axes@Box-Muller with sin (same law, other numbers)
engine/dataset/sweep.c@s/\(k \/ stride\) % s->axis\[i\]\.n/k % s->axis[i].n/@sweep|test_sweep_axes@case index decoding
engine/dataset/sweep.c@s/x\[0\] \+ \(x\[1\] - x\[0\]\) \* u;/x[0] + (x[1] - x[0]) * u * 0.5;/@sweep|test_sweep_axes@uniform axis covers half its range
engine/dataset/sweep.c@s/appears twice in set/APPEARS TWICE/@hostile@duplicate set key message
engine/dataset/measure.c@s/m->snr_db \/ 20\.0/m->snr_db \/ 10.0/@test_measure|sweep@noise sigma from snr_db/10
elements/ball_bearing.c@s/b->delta \* sqrt\(b->delta\)/b->delta * pow(b->delta, 0.4)/@test_ball_bearing@Hertz exponent 1.4
elements/ball_bearing.c@s/double kq = 1\.5 \* s->k/double kq = 1.4 * s->k/@test_ball_bearing@contact Jacobian
elements/rolling_bearing.c@s/"BPFO", 0\.5 \* g->n/"BPFO", 0.52 * g->n/@test_ball_bearing|test_roller_bearing|test_metadata@BPFO frequency
elements/rolling_bearing.c@s/"BSF", g->dm \* fr \/ \(2 \* g->d\)/"BSF", g->dm * fr \/ g->d/@test_ball_bearing|test_roller_bearing|test_metadata@BSF frequency
engine/solve/jaccheck.c@s/d1 \* q \/ \(1\.0 - q\)/d1 * q/@test_jacobian@Jacobian check: kink limit extrapolated one term short
elements/rolling_bearing.c@s/drop \+= p->race == HZU_RACE_OUTER \? -sag : sag;/drop += sag;/@test_ball_bearing|test_roller_bearing@race curvature deepens an outer-race pit
elements/rolling_bearing.h@s/\*h = p->drop \* cos\(a \* x\);/*h = p->drop * cos(0.5 * a * x);/@test_ball_bearing|test_roller_bearing@half-sine pit profile twice as wide
elements/rolling_bearing.h@s/\*rate = dphi - 1\.0;/*rate = dphi;/@test_ball_bearing|test_roller_bearing@inner-race pit does not turn with the shaft
elements/ball_bearing.c@s/double turn = turns \? k->tho : 0\.0;/double turn = 0.0;/@test_ball_bearing|test_jacobian|^cli$@planet bearing: the turning outer race does not carry the cage
elements/roller_bearing.c@s/double r9 = cbrt\(cbrt\(delta\)\);/double r9 = sqrt(sqrt(delta));/@test_roller_bearing@roller contact exponent 5/4 instead of 10/9
elements/gear_mesh.c@s/double kh = M_PI \* u->E \* weff \/ \(4/double kh = 1.1 * M_PI * u->E * weff \/ (4/@test_gear_mesh|test_metadata@Hertzian mesh stiffness +10 %
elements/gear_mesh.c@s/"GMF", s->t\[0\]\.z \* fp/"GMF", s->t[1].z * fp/@test_gear_mesh|test_metadata@GMF with the gear's teeth
elements/gear_mesh.c@s/H\[L_TC\]\[L_TC\] = -\(c\.lever\[0\] \* c\.n\[0\] \+ c\.lever\[1\] \* c\.n\[1\]\);/H[L_TC][L_TC] = 0;/@^cli$@carried mesh: geometric stiffness of the turning line
elements/gear_mesh.c@s/\(bb == L_TC \? -c\.dk \* d : 0\.0\)/(bb == L_TC ? 0.0 : 0.0)/@^cli$@carried mesh: stiffness phase against the carrier angle
elements/linear_coupling.c@s/return 0\.5 \* s->k \* d \* d;/return s->k * d * d;/@test_linear@spring energy
elements/roller_bearing.c@s/"k_race_contact", s->k1,/"k_race_contact", s->k,/@test_metadata@metadata: k_race_contact published as the combined K
elements/roller_bearing.c@s/"k_contact", s->k, "N\/m\^\(10\/9\)"/"k_contact", s->k1, "N\/m^(10\/9)"/@test_metadata@metadata: roller k_contact published as one race's
elements/roller_bearing.c@s/s->k1 = s->k \* pow\(2\.0, 10\.0 \/ 9\.0\);/s->k1 = s->k;/@test_metadata@metadata: a given K's race contact not 2^(10/9) K
elements/roller_bearing.c@s/"c_contact", s->c,/"c_contact", 1.1 * s->c,/@test_metadata@metadata: roller c_contact +10 %
elements/roller_bearing.c@s/"slip", s->slip, ""/"slip", 2 * s->slip, ""/@test_metadata@metadata: roller slip doubled
elements/ball_bearing.c@s/"k_contact", s->k, "N\/m\^1\.5"/"k_contact", s->ki, "N\/m^1.5"/@test_metadata@metadata: ball k_contact published as the inner contact's
elements/ball_bearing.c@s/"c_contact", s->c,/"c_contact", 0.9 * s->c,/@test_metadata@metadata: ball c_contact -10 %
elements/ball_bearing.c@s/"ball_jitter", s->jitter,/"ball_jitter", 0.5 * s->jitter,/@test_metadata@metadata: ball_jitter halved
elements/ball_bearing.c@s/"slip", s->slip, ""/"slip", 1.5 * s->slip, ""/@test_metadata@metadata: ball slip +50 %
elements/rolling_bearing.c@s/"FTF", 0\.5 \* fr \* \(1 - gamma\)/"FTF", 0.5 * fr * (1 + gamma)/@test_metadata@metadata: FTF with 1 + gamma
elements/rolling_bearing.c@s/"BPFI", 0\.5 \* g->n \* fr \* \(1 \+ gamma\)/"BPFI", 0.5 * g->n * fr/@test_metadata@metadata: BPFI without the cage term
elements/rolling_bearing.c@s/"2BSF", g->dm \* fr \/ g->d/"2BSF", g->dm * fr \/ (2 * g->d)/@test_metadata@metadata: 2BSF as BSF
elements/rolling_bearing.c@s/pits\[k\]\.drop \* 1e6/pits[k].drop * 1e3/@test_metadata@metadata: defect drop in mm labelled um
elements/rolling_bearing.c@s/2 \* pits\[k\]\.half \* 180/pits[k].half * 180/@test_metadata@metadata: defect width angle halved
elements/gear_mesh.c@s/fg = fabs\(ev->v\[s->tg\]\)/fg = fabs(ev->v[s->tp])/@test_metadata@metadata: f_gear from the pinion's speed
elements/gear_mesh.c@s/"contact_ratio", s->eps/"contact_ratio", 1.02 * s->eps/@test_metadata@metadata: contact ratio +2 %
elements/gear_mesh.c@s/"k_min", s->k_min/"k_min", s->k_mean/@test_metadata@metadata: k_min published as the mean
elements/gear_mesh.c@s/"k_max", s->k_max/"k_max", 1.01 * s->k_max/@test_metadata@metadata: k_max +1 %
elements/gear_mesh.c@s/"damping", s->cm/"damping", 2 * s->cm/@test_metadata@metadata: mesh damping doubled
elements/gear_mesh.c@s/"f_carrier", fabs\(fc\)/"f_carrier", fabs(2 * fc)/@test_metadata@metadata: f_carrier doubled
elements/gear_mesh.c@s/fabs\(ev->v\[s->tp\] \/ \(2 \* M_PI\) - fc\)/fabs(ev->v[s->tp] \/ (2 * M_PI))/@test_metadata@metadata: a carried mesh's GMF at the absolute speed
elements/gear_mesh.c@s/o->sp\.ws \* 1e3, o->sp\.h \* 1e3/o->sp.h * 1e3, o->sp.ws * 1e3/@test_metadata@metadata: spall width and depth swapped
elements/lowpass.c@s/1\.0 \/ \(2 \* M_PI \* s->tau\)/1.0 \/ s->tau/@test_metadata@metadata: lowpass cutoff in rad/s labelled Hz
elements/force.c@s/if \(s->torque\) out\[1\] = out\[0\];/if (s->torque) out[1] = 0;/@test_metadata@output: a brake's torque not its value
elements/motor.c@s/double T = s->t0 \+ s->dm \* \(w - ev->v\[s->dof\]\);/double T = s->t0 + s->dm * w;/@test_metadata|test_gearbox@output: motor torque ignores the speed
elements/unbalance.c@s/out\[1\] = s->me \* w \* w \* sin\(a\);/out[1] = s->me * w * w * cos(a);/@test_metadata@output: unbalance fy with cos
elements/lugre.c@s/if \(s->torque\) out\[2\] = out\[0\];/if (s->torque) out[2] = out[1];/@test_metadata@output: LuGre torque is its bristle state
elements/prescribed_speed.c@s/if \(s->torque\) out\[1\] = out\[0\];/if (s->torque) out[1] = -out[0];/@test_metadata@output: prescribed-speed torque of the wrong sign
elements/linear_coupling.c@s/s->c \* \(side\(ev->v, s->a\) - side\(ev->v, s->b\)\);/s->c * side(ev->v, s->a);/@test_linear@damper ignores its second end
EOF
)

killed=0 survived=0 invalid=0
report=()
# the restored file gets a new mtime: mv keeps the copy's, older than the mutant's object, and
# make would then keep the mutant compiled into every later build
restore() { [ -n "${file:-}" ] && [ -f "$file.mutate-orig" ] && mv "$file.mutate-orig" "$file" && touch "$file"; }
trap 'restore; exit 130' INT TERM
# the tests must pass on the code as it is, or a mutant would count as killed by a failure of
# its own
if [ -n "${MUTATE_ONLY:-}" ]; then
  MUTANTS=$(while IFS='@' read -r f e t w; do
    [ -n "$f" ] && [[ $w =~ $MUTATE_ONLY ]] && printf '%s@%s@%s@%s\n' "$f" "$e" "$t" "$w"
  done <<<"$MUTANTS")
  [ -n "$MUTANTS" ] || { echo "mutate.sh: no mutant matches '$MUTATE_ONLY'" >&2; exit 2; }
fi
all_tests=$(while IFS='@' read -r f e t w; do [ -n "$f" ] && printf '%s|' "$t"; done <<<"$MUTANTS")
all_tests=${all_tests%|}
if ! cmake --build "$build" -j2 >/dev/null 2>&1 || ! (cd "$build" && ctest --no-tests=error -R "^($all_tests)\$" >/dev/null 2>&1); then
  echo "mutate.sh: the tests fail without a mutant (cd $build && ctest -R '^($all_tests)\$')" >&2
  exit 2
fi
while IFS='@' read -r -u 3 file expr tests what; do
  [ -n "$file" ] || continue
  cp "$file" "$file.mutate-orig"
  sed -E -i "$expr" "$file"
  if cmp -s "$file" "$file.mutate-orig"; then
    report+=("INVALID  $what ($file: the edit matched nothing)")
    invalid=$((invalid + 1))
  elif ! cmake --build "$build" -j2 </dev/null >/dev/null 2>&1; then
    report+=("INVALID  $what (does not build)")
    invalid=$((invalid + 1))
  elif (cd "$build" && ctest --no-tests=error -R "^($tests)\$" </dev/null >/dev/null 2>&1); then
    report+=("SURVIVED $what ($file; $tests pass)")
    survived=$((survived + 1))
  else
    report+=("killed   $what ($tests)")
    killed=$((killed + 1))
  fi
  restore
  file=
done 3<<<"$MUTANTS"
cmake --build "$build" -j2 >/dev/null 2>&1
printf '%s\n' "${report[@]}"
total=$((killed + survived))
echo "mutation score: $killed of $total killed ($survived survived, $invalid invalid)"
[ "$survived" -eq 0 ]

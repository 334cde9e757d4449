#!/usr/bin/env bash
# Mutation testing: applies each mutant (one sed edit to the analysis, dataset or element code),
# rebuilds, runs the tests that should notice, and reports which mutants survive.  A surviving
# mutant is a behaviour no test pins down.  Not part of `make test` (it rebuilds ~25 times).
#   usage: tests/mutate.sh [BUILD_DIR]      (default: build; restored and rebuilt at the end)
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

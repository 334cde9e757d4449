#!/bin/bash
# Lin & Parker 1999's example planetary set: `hertz modes` against the paper's natural frequencies
# for 3, 4 and 5 planets, every degenerate pair included, within 1%, and against an independent
# eigen-solution of their analytical matrices to 1e-4.   Usage: lin_parker_test.sh HERTZ SRC
#
# PUBLISHED: the natural frequencies (Hz, one decimal) that Lin & Parker tabulate for their example
# system (parameters: their Table 1, the defaults of the model), as transcribed with those
# parameters by an open-source drivetrain package's test suite — the paper itself was not at hand.  EXACT: the eigen-solution of their
# mass and stiffness matrices written out independently of hertz, tests/reference/lin_parker_1999.py.
# 0 Hz is the rigid rotation (no sun or carrier torsional support): hertz modes counts it apart.
set -u
HERTZ=$1
SRC=$2
MODEL=$SRC/models/examples/lin_parker_1999.lua
declare -A PUBLISHED EXACT
# rotational modes, then the translational pairs (each twice), then the planet modes (N - 3 times)
PUBLISHED[3]="1475.7 1930.3 2658.3 7462.8 11775.3
  743.2 1102.4 1896.0 2276.4 6986.3 9647.9  743.2 1102.4 1896.0 2276.4 6986.3 9647.9"
PUBLISHED[4]="1536.6 1970.6 2625.7 7773.6 13071.1
  727.0 1091.0 1892.8 2342.5 7189.9 10437.6  727.0 1091.0 1892.8 2342.5 7189.9 10437.6
  1808.2 5963.8 6981.7"
PUBLISHED[5]="1567.4 2006.1 2614.8 8065.4 14253.1
  710.0 1072.0 1888.1 2425.3 7382.4 11172.3  710.0 1072.0 1888.1 2425.3 7382.4 11172.3
  1808.2 5963.8 6981.7  1808.2 5963.8 6981.7"
EXACT[3]="743.16 743.16 1102.42 1102.42 1475.75 1896.02 1896.02 1930.35 2276.38 2276.38 2658.32 6986.30 6986.30 7462.80 9647.91 9647.91 11775.27"
EXACT[4]="727.27 727.27 1091.16 1091.16 1536.54 1808.18 1892.82 1892.82 1970.59 2342.50 2342.50 2625.65 5963.76 6981.71 7189.95 7189.95 7773.55 10437.56 10437.56 13071.11"
EXACT[5]="710.05 710.05 1072.01 1072.01 1567.40 1808.18 1808.18 1888.08 1888.08 2006.08 2425.30 2425.30 2614.80 5963.76 5963.76 6981.71 6981.71 7382.38 7382.38 8065.39 11172.31 11172.31 14253.09"
CHECK='
import json, sys
N, what, tol = sys.argv[1], sys.argv[2], float(sys.argv[3])
ref = sorted(float(x) for x in sys.argv[4].split())
got = sorted(m["frequency_hz"] for m in json.load(sys.stdin)["modes"])
if len(got) != len(ref):
    print("FAIL: N = %s: %d modes, want %d (%s)" % (N, len(got), len(ref), what)); sys.exit(1)
bad = [(g, r) for g, r in zip(got, ref) if abs(g / r - 1) > tol]
for g, r in bad: print("FAIL: N = %s: %.2f Hz, want %.2f Hz (%s)" % (N, g, r, what))
print("%s N = %s: %d modes within %g%% of %s (worst %.3g%%)" % ("ok  " if not bad else "FAIL", N,
      len(ref), 100 * tol, what, 100 * max(abs(g / r - 1) for g, r in zip(got, ref))))
sys.exit(1 if bad else 0)
'
fail=0
for N in 3 4 5; do
  json=$("$HERTZ" modes "$MODEL" --set planets=$N --json) || { echo "FAIL: hertz modes (N = $N) exited $?"; fail=1; continue; }
  /usr/bin/python3 -c "$CHECK" "$N" "the published table" 0.01 "${PUBLISHED[$N]}" <<<"$json" || fail=1
  /usr/bin/python3 -c "$CHECK" "$N" "the exact eigen-solution" 1e-4 "${EXACT[$N]}" <<<"$json" || fail=1
done
# Other parameter sets: a 20 deg set with its own base radii (refused before: its bookkeeping tooth
# counts fell below the 20 deg undercut limit, which plays no part in a linear mesh given base
# radii), a 20 deg four-planet set with stiffer meshes and a sun torsional support (no rigid
# rotation), and a five-planet set at 22.5 deg with softer planet bearings and a stiffer carrier
# bearing.  No published table of their frequencies was found: each is checked against the exact
# eigen-solution of the analytical matrices (tests/reference/lin_parker_1999.py, same parameters)
# to 1e-4, every mode and multiplicity included.
sets=("3 pressure_angle_deg=20 rb_p=0.013 rb_s=0.03 rb_r=0.056 r_c=0.045"
      "4 pressure_angle_deg=20 k_sp=8e8 k_rp=6e8 k_su=2e8"
      "5 pressure_angle_deg=22.5 k_p=5e7 k_c=5e8 m_p=0.5 Ir2_p=0.45")
for set in "${sets[@]}"; do
  N=${set%% *}
  args=(--set planets=$N)
  for kv in ${set#* }; do args+=(--set "$kv"); done
  exact=$(/usr/bin/python3 "$SRC/tests/reference/lin_parker_1999.py" $N ${set#* } | cut -d' ' -f2-) ||
    { echo "FAIL: the exact solution for '$set'"; fail=1; continue; }
  json=$("$HERTZ" modes "$MODEL" "${args[@]}" --json) || { echo "FAIL: hertz modes ($set) exited $?"; fail=1; continue; }
  /usr/bin/python3 -c "$CHECK" "$N" "the exact eigen-solution, ${set#* }" 1e-4 "$exact" <<<"$json" || fail=1
done
exit $fail

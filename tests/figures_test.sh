#!/usr/bin/env bash
# The figures (hertz frf --plot, campbell --plot, plot) from the command line, as an attacker
# feeds them: model names, model paths, parameter names and units, --param, sidecar element,
# key, channel and parameter names, data file names and output paths holding quotes, newlines,
# backslashes, backquotes, `system`, $(...), ';', '<cmd' and '|cmd'.  Nothing may run (no HACKED*
# file appears in the working folder) and the figure is still drawn, or hertz refuses the input
# with a one-line error that is not gnuplot's.  Then the look: the FRF panels' frame columns
# measured on the PNG, the Campbell lines' styles and axis label read from the SVG.
#   usage: figures_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$(realpath "$2")
. "$(dirname "$0")/test_lib.sh"
if ! command -v gnuplot >/dev/null; then
  echo "FAIL gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)"
  exit 1
fi
PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3)
cd "$work" || exit 1
T=$SRC/models/examples/two_mass.lua

# figure WHAT FIG -- ARGS...: no HACKED* file; the figure FIG drawn (exit 0), or a refusal
# (exit 1, one line on stderr, gnuplot never reached)
figure() {
  local what=$1 fig=$2
  shift 3
  rm -f HACKED*
  "$HERTZ" "$@" >out.txt 2>err.txt
  local rc=$?
  local ran
  ran=$(ls -A | grep '^HACKED' | tr '\n' ' ')
  if [ -n "$ran" ]; then
    bad "$what: a command ran: $ran"
  elif [ $rc -eq 0 ] && { [ "$(head -c 8 "$fig" 2>/dev/null | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] ||
    grep -q '<svg' "$fig" 2>/dev/null; } && [ ! -s err.txt ]; then
    ok "$what: figure drawn ($(stat -c %s "$fig") bytes), nothing ran, gnuplot silent"
  elif [ $rc -eq 1 ] && [ "$(wc -l <err.txt)" -eq 1 ] && ! grep -q gnuplot err.txt && [ ! -e "$fig" ]; then
    ok "$what: refused: $(cut -c1-100 err.txt)"
  else
    bad "$what: exit $rc, stderr: $(head -c 400 err.txt)"
  fi
}

# Lua string literals of the hostile names (the repro's first); each would run `touch HACKED_n`
lua_names=(
  "x'\\nsystem 'touch HACKED_1'\\nset title 'y"
  "x\\\"\\nsystem \\\"touch HACKED_2\\\"\\n#"
  "\`touch HACKED_3\`"
  "\$(touch HACKED_4)"
  "';system 'touch HACKED_5';#"
  "a\\\\\\nsystem 'touch HACKED_6'"
  "@x_1^{2}&{b}~"
)
# 1. the model's name (repro 09), in the FRF title; its DOF names too
for i in "${!lua_names[@]}"; do
  printf 'model "%s"\nlocal b = body{name = "b", dofs = {"x"}, mass = 1}\nspring{name = "k", a = b.x, k = 1e4, c = 1}\n' \
    "${lua_names[$i]}" >"name$i.lua"
  figure "frf, model name $i" f$i.png -- frf "name$i.lua" --input b.x --output b.x --points 50 --out f$i.csv --plot f$i.png
done
printf 'model "m"\nlocal b = body{name = "%s", dofs = {"x"}, mass = 1}\nspring{name = "k", a = b.x, k = 1e4, c = 1}\n' \
  "${lua_names[0]}" >dofname.lua
figure "frf, DOF name" fd.png -- frf dofname.lua --input $'x\'\nsystem \'touch HACKED_1\'\nset title \'y.x' \
  --output $'x\'\nsystem \'touch HACKED_1\'\nset title \'y.x' --points 50 --out fd.csv --plot fd.png

# 2. the model's path, in the Campbell title and the default CSV name
paths=("c';system 'touch HACKED_p1';#.lua" "m\`touch HACKED_p2\`.lua" "m\$(touch HACKED_p3).lua"
  $'m\'\nsystem \'touch HACKED_p4\'\n#.lua' "m\\\\';system 'touch HACKED_p5';#.lua")
for i in "${!paths[@]}"; do
  cp "$T" "${paths[$i]}"
  figure "campbell, model path $i" c$i.png -- campbell "${paths[$i]}" --param k --range 1e4:4e4:3 --plot c$i.png
  figure "frf, model path $i" fp$i.svg -- frf "${paths[$i]}" --input m2.x --output m2.x --points 20 --plot fp$i.svg
done

# 3. a parameter's name and unit (the --param name, the x axis label, the CSV header)
printf 'model "pm"\nlocal k = param{name = "%s", default = 1e4, unit = "%s"}\nlocal b = body{name = "b", dofs = {"x"}, mass = 1}\nspring{name = "k", a = b.x, k = k, c = 1}\n' \
  "${lua_names[0]}" "${lua_names[2]}" >param.lua
figure "campbell, --param name and unit" cp.png -- campbell param.lua --param $'x\'\nsystem \'touch HACKED_1\'\nset title \'y' \
  --range 1e4:4e4:3 --out cp.csv --plot cp.png

# 4. output paths: quotes and substitutions, a pipe for gnuplot's `set output '|cmd'`, and a CSV
# named like gnuplot's '<cmd' input
figure "frf, --plot with a quote and backquotes" "o'\`touch HACKED_o1\`.png" -- frf "$T" --input m2.x --output m2.x --points 20 --plot "o'\`touch HACKED_o1\`.png"
figure "frf, --plot '|touch HACKED_o2.png'" "|touch HACKED_o2.png" -- frf "$T" --input m2.x --output m2.x --points 20 --plot "|touch HACKED_o2.png"
figure "frf, --out '<touch HACKED_o3'" fo3.png -- frf "$T" --input m2.x --output m2.x --points 20 --out "<touch HACKED_o3" --plot fo3.png
figure "campbell, --out and --plot with newlines" $'c\n\'o.svg' -- campbell "$T" --param k --range 1e4:4e4:3 --out $'c\nsystem \'touch HACKED_o4\'\n.csv' --plot $'c\n\'o.svg'

# 5. a hand-written sidecar: element, key, channel and parameter names, and the data file's name
"$HERTZ" run "$SRC/models/bearing_rig.lua" --t-end 0.2 --set defect=outer --out r.csv -q
"$HERTZ" run "$SRC/models/bearing_rig.lua" --t-end 0.2 --set defect=outer --set speed_rpm=1800 --out r2.csv -q
E=$'b\'\nsystem \'touch HACKED_s1\'\n#'
K=$'BPFO\'\nsystem \'touch HACKED_s2\'\n#'
C="s'\`touch HACKED_s3\`\$(touch HACKED_s4);x"
P=$'speed\'\nsystem \'touch HACKED_s5\'\n#'
D="r'\`touch HACKED_s6\`\$(touch HACKED_s7).csv"
$PY - "$E" "$K" "$C" "$P" "$D" <<'EOF'
import sys, json
e, k, c, p, d = sys.argv[1:6]
def edit(src, dst, value):
    y = open(src + ".yaml").read()
    q = json.dumps  # a JSON string is a YAML double-quoted scalar
    y = y.replace("\n  bearing_test:\n", "\n  " + q(e) + ":\n", 1)
    y = y.replace("\n      BPFO:", "\n      " + q(k) + ":", 1)
    y = y.replace("{name: sensor,", "{name: " + q(c) + ",", 1)
    y = y.replace("columns: [t, sensor,", "columns: [t, " + q(c) + ",", 1)
    y = y.replace("\nparameters:\n", "\nparameters:\n  " + q(p) + ": %d\n" % value, 1)
    lines = open(src).read().split("\n", 1)
    open(dst + ".yaml", "w").write(y)
    open(dst, "w").write(lines[0].replace("t,sensor,", "t," + c + ",", 1) + "\n" + lines[1])
# two runs, at 1500 and 1800 rpm, for the trend; the second under a hostile file name
edit("r.csv", "r.csv", 1500)
edit("r2.csv", d, 1800)
EOF
figure "plot, hostile sidecar names" s.png -- plot "$D" r.csv --channel "$C" --marks "$K,FTF" --band 1500:2000 --out s.png
figure "plot, --out '|touch HACKED_o5.png'" "|touch HACKED_o5.png" -- plot r.csv --channel "$C" --out "|touch HACKED_o5.png"
figure "plot --trend, hostile sidecar names" t.svg -- plot "$D" r.csv --channel "$C" --trend "$P" --at "$E.BPFI" --out t.svg

# the figures' look ---------------------------------------------------------------------------
# FRF: both panels' frame (the black border) in the same pixel columns, measured on the PNG
"$HERTZ" frf "$SRC/models/gearbox_24dof.lua" --input pinion.y --output outer1.y --plot frf.png --out frf.csv >/dev/null
"$HERTZ" frf "$SRC/models/gearbox_24dof.lua" --input pinion.y --output outer1.y --plot frfl.png --out frfl.csv --linear-freq >/dev/null
for f in frf.png frfl.png; do
  cols=$($PY - "$f" <<'EOF'
import sys
try:
    from PIL import Image
    import numpy as np
except ImportError:
    print("skip"); sys.exit(0)
a = np.asarray(Image.open(sys.argv[1]).convert("RGB")).astype(int)
black = (a.max(axis=2) < 60)
h = a.shape[0]
out = []
for r0, r1 in ((0, h // 2), (h // 2, h)):
    b = black[r0:r1]
    # the longest run of black pixels down each column: the frame's sides span the panel
    best = np.zeros(b.shape[1], int)
    run = np.zeros(b.shape[1], int)
    for row in b:
        run = np.where(row, run + 1, 0)
        best = np.maximum(best, run)
    sides = np.nonzero(best > 0.6 * best.max())[0]
    out += [sides.min(), sides.max()]
print(*out)
EOF
)
  read -r l1 r1 l2 r2 <<<"$cols"
  if [ "$cols" = skip ]; then echo "  skip FRF frame: python3-pil or numpy missing"
  elif [ "$l1" = "$l2" ] && [ "$r1" = "$r2" ] && [ "$l1" -ge 95 ] && [ "$l1" -le 105 ] && [ "$r1" -ge 955 ] && [ "$r1" -le 965 ]; then
    ok "$f: both panels' frame at columns $l1..$r1 (fixed margins 0.10, 0.96 of 1000 px)"
  else bad "$f: frames at $l1..$r1 and $l2..$r2"; fi
done
# the log grid: 2000 points from 1 to 10 kHz, as many per decade (the CSV keeps its columns)
awk -F, 'NR == 1 { h = $0 } NR == 2 { a = $1 } NR == 3 { b = $1 } NR == 2001 { z = $1 }
  END { r = b / a; exit !(h == "f_hz,re,im,magnitude,phase_deg" && a == 1 && z == 10000 && r > 1.0046 && r < 1.0047) }' frf.csv &&
  ok "frf: log-spaced frequencies 1..10000 Hz, ratio $(awk -F, 'NR == 2 { a = $1 } NR == 3 { print $1 / a }' frf.csv)" || bad "frf grid: $(sed -n 1,3p frf.csv | tr '\n' ' ')"
awk -F, 'NR == 2 { a = $1 } NR == 3 { b = $1 } END { exit !(a == 1 && b > 6.00200 && b < 6.00201) }' frfl.csv &&
  ok "frf --linear-freq: equal steps of 9999/1999 Hz, as before" || bad "frf --linear-freq grid: $(sed -n 2,3p frfl.csv | tr '\n' ' ')"
"$HERTZ" frf "$T" --input m2.x --output m2.x --range 0:100 --points 11 --out z.csv --plot z.png >/dev/null 2>err.txt &&
  [ "$(sed -n 3p z.csv | cut -d, -f1)" = 10 ] && ok "frf from 0 Hz: linear grid and axis" || bad "frf from 0 Hz: $(cat err.txt)"

# Campbell: 18 excitation lines, each its own (colour, dash, point); the x axis names the unit
"$HERTZ" campbell "$SRC/models/gearbox_24dof.lua" --param load_Nm --range 20:70:6 --orders GMF,BPFO,BPFI,2BSF,FTF,BSF,fr \
  --harmonics 6 --fmax 1200 --out camp.csv --plot camp.svg >/dev/null
res=$($PY - camp.svg <<'EOF'
import re, sys
svg = open(sys.argv[1]).read()
groups = re.split(r'<g id="gnuplot_plot_\d+" >', svg)[1:]
styles = {}
for g in groups:
    t = re.match(r'<title>(.*?)</title>', g)
    # the modes (one title for all, the others untitled) and the crossings are not lines
    if not t or t.group(1) in ("natural frequencies", "crossings") or t.group(1).startswith("gnuplot_plot_"):
        continue
    col = re.search(r"<path stroke='(rgb\([^)]*\))'", g)
    dash = re.search(r"stroke-dasharray='([^']*)'", g)
    pt = re.search(r"#gpPt(\d+)", g)
    styles[t.group(1)] = (col and col.group(1), dash and dash.group(1), pt and pt.group(1))
vals = list(styles.values())
label = "load_Nm (N*m)" in svg
print(len(vals), len(set(vals)), int(label), int(all(all(v) for v in vals)))
EOF
)
read -r nl nd lab full <<<"$res"
[ "$nl" -eq 18 ] && [ "$nd" -eq 18 ] && [ "$full" -eq 1 ] && ok "campbell: $nl excitation lines, $nd distinct (colour, dash, point)" ||
  bad "campbell styles: $res"
[ "$lab" -eq 1 ] && ok "campbell: x axis 'load_Nm (N*m)'" || bad "campbell: no unit on the x axis"
finish

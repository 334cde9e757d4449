#!/usr/bin/env bash
# The Lua sandbox against hostile model files: every limit (instructions, memory, wall clock)
# holds inside every metamethod, message handler and callback, a pcall cannot catch it, and the
# doors that run code outside the limits (__gc finalizers, weak tables, chains of __call) are
# closed.  Names, strings with NUL bytes and non-finite numbers are refused where they enter.
# Each case asserts the exact message and the exit code; `timeout` only guards the suite.
#   usage: sandbox_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$(realpath "$2")
. "$(dirname "$0")/test_lib.sh"
cd "$work" || exit 1

# expect NAME WANT_RC MESSAGE FILE [VAR=VALUE...]   runs `hertz check FILE`; the first error
# line must be MESSAGE, or start with it if it ends with '*'
expect() {
  local name=$1 want_rc=$2 want=$3 file=$4
  shift 4
  env "$@" timeout 120 "$HERTZ" check "$file" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  local got
  got=$(grep 'hertz: error' "$work/stderr" | head -1)
  if [ "$rc" -eq 124 ]; then
    bad "$name: still running after 120 s"
  elif [ "$rc" -ne "$want_rc" ]; then
    bad "$name: exit $rc, want $want_rc ($(head -c 300 "$work/stderr"))"
  elif [ "$got" != "hertz: error: $want" ] && ! { [ "${want%\*}" != "$want" ] &&
         [ "${got#hertz: error: "${want%\*}"}" != "$got" ]; }; then
    bad "$name: message '$got', want 'hertz: error: $want'"
  else
    ok "$name"
  fi
}

TAIL='local b = body{name = "b", dofs = {"x"}, mass = 1}
spring{a = b.x, k = 1}'

# ---- every limit inside every metamethod -------------------------------------------------------
# Line 1 is the payload: an endless loop (instructions, wall clock) or an endless allocation
# (memory).  Line 2 makes `o`, whose metatable runs the payload for event EV; the trigger runs
# inside pcall three times: if pcall caught the limit, the model would go on to its last line.
payload_instr='function payload() while true do end end'
payload_mem='function payload() local t = {} while true do t[#t + 1] = {} end end'
triggers=(
  "__index|local _ = o.x"
  "__newindex|o.x = 1"
  "__call|o()"
  "__tostring|tostring(o)"
  "__concat|local _ = o .. 's'"
  "__eq|local _ = o == setmetatable({}, mt)"
  "__lt|local _ = o < o"
  "__le|local _ = o <= o"
  "__len|local _ = #o"
  "__unm|local _ = -o"
  "__add|local _ = o + 1"
  "__sub|local _ = o - 1"
  "__mul|local _ = o * 2"
  "__div|local _ = o / 2"
  "__mod|local _ = o % 2"
  "__pow|local _ = o ^ 2"
  "__idiv|local _ = o // 2"
  "__band|local _ = o & 1"
  "__bor|local _ = o | 1"
  "__bxor|local _ = o ~ 1"
  "__shl|local _ = o << 1"
  "__shr|local _ = o >> 1"
  "__bnot|local _ = ~o"
  "__close|do local c <close> = o end"
  "__pairs|for _ in pairs(o) do end"
  "__tostring|local _ = string.format('%s', o)"
)
k=0
for entry in "${triggers[@]}"; do
  ev=${entry%%|*}
  trig=${entry#*|}
  k=$((k + 1))
  for lim in instr mem time; do
    f="mm${k}_$lim.lua"
    if [ $lim = mem ]; then echo "$payload_mem" >"$f"; else echo "$payload_instr" >"$f"; fi
    cat >>"$f" <<EOF
mt = {$ev = function() payload() end}; o = setmetatable({}, mt)
for i = 1, 3 do pcall(function() $trig end) end
error("the limit was caught")
$TAIL
EOF
  done
  expect "$ev ($trig): instructions" 1 "mm${k}_instr.lua:1: instruction limit exceeded (5 million; raise it with HERTZ_LUA_INSTRUCTIONS_M): an endless loop in the model?" "mm${k}_instr.lua" HERTZ_LUA_INSTRUCTIONS_M=5
  expect "$ev: memory" 1 "mm${k}_mem.lua: the model exceeded its memory limit (16 MiB); raise it with HERTZ_LUA_MEMORY_MB" "mm${k}_mem.lua" HERTZ_LUA_MEMORY_MB=16
  expect "$ev: wall clock" 1 "mm${k}_time.lua:1: time limit exceeded (1 s of wall clock; raise it with HERTZ_LUA_SECONDS)" "mm${k}_time.lua" HERTZ_LUA_SECONDS=1 HERTZ_LUA_INSTRUCTIONS_M=1000000
done

# the same limits in the other places Lua code runs: message handlers, callbacks of the C
# library, loaded chunks, and a loop of pcalls (the hook fires inside the caught function)
others=(
  "xpcall handler|xpcall(error, function() payload() end)"
  "xpcall body|xpcall(payload, function(m) return m end)"
  "gsub callback|string.gsub('a', 'a', function() payload() end)"
  "sort comparator|table.sort({3, 2, 1}, function() payload() end)"
  "load chunk|load('payload()')()"
  "required module|require 'hostile'"
  "pcall loop|while true do pcall(payload) end"
)
# the module runs the payload of the model that requires it (globals are shared)
mkdir -p req/lib
echo 'payload()' >req/lib/hostile.lua
for entry in "${others[@]}"; do
  what=${entry%%|*}
  trig=${entry#*|}
  tag=req/cb_$(echo "$what" | tr ' ' '_')
  for lim in instr mem time; do
    f="${tag}_$lim.lua"
    if [ $lim = mem ]; then echo "$payload_mem" >"$f"; else echo "$payload_instr" >"$f"; fi
    cat >>"$f" <<EOF
for i = 1, 3 do pcall(function() $trig end) end
error("the limit was caught")
$TAIL
EOF
  done
  expect "$what: instructions" 1 "${tag}_instr.lua:1: instruction limit exceeded (5 million; raise it with HERTZ_LUA_INSTRUCTIONS_M): an endless loop in the model?" "${tag}_instr.lua" HERTZ_LUA_INSTRUCTIONS_M=5
  expect "$what: memory" 1 "${tag}_mem.lua: the model exceeded its memory limit (16 MiB); raise it with HERTZ_LUA_MEMORY_MB" "${tag}_mem.lua" HERTZ_LUA_MEMORY_MB=16
  expect "$what: wall clock" 1 "${tag}_time.lua:1: time limit exceeded (1 s of wall clock; raise it with HERTZ_LUA_SECONDS)" "${tag}_time.lua" HERTZ_LUA_SECONDS=1 HERTZ_LUA_INSTRUCTIONS_M=1000000
done

# ---- code that would run outside the limits -------------------------------------------------------
# __gc: Lua runs finalizers with hooks off, at a collection step or at lua_close
printf 'setmetatable({}, {__gc = function() while true do end end})\n%s\n' "$TAIL" >gc1.lua
expect "__gc finalizer" 1 "gc1.lua:1: setmetatable: '__gc' is not available in the sandbox (finalizers would run outside its limits)" gc1.lua
# __gc = false marks the object for finalization as well; the function set later would run
printf 'local mt = {__gc = false}\nlocal o = setmetatable({}, mt)\nmt.__gc = function() while true do end end\n%s\n' "$TAIL" >gc2.lua
expect "__gc = false, set later" 1 "gc2.lua:2: setmetatable: '__gc' is not available in the sandbox (finalizers would run outside its limits)" gc2.lua
# __gc added after setmetatable: the object keeps the metatable it was given; the collector
# runs (a million garbage tables) and the model ends normally
printf 'local mt = {}\nlocal o = setmetatable({}, mt)\nmt.__gc = function() while true do end end\nfor i = 1, 1e6 do local t = {i} end\n%s\n' "$TAIL" >gc3.lua
if timeout 120 "$HERTZ" check gc3.lua >/dev/null 2>&1; then ok "__gc added later never runs"; else bad "__gc added later: $(timeout 120 "$HERTZ" check gc3.lua 2>&1 | tail -1)"; fi
# the finalizer hang as it was found: an endless finalizer, then garbage enough for a collection
printf 'setmetatable({}, {__gc = function() while true do end end})\nfor i = 1, 1e6 do local t = {i} end\n%s\n' "$TAIL" >gc4.lua
expect "the finalizer reproducer" 1 "gc4.lua:1: setmetatable: '__gc' is not available in the sandbox (finalizers would run outside its limits)" gc4.lua
printf 'local mt = {}\nsetmetatable({}, {__mode = "k"})\n' >wk.lua
expect "__mode" 1 "wk.lua:2: setmetatable: '__mode' is not available in the sandbox (weak tables are cleared by the collector, whose work would run outside its limits)" wk.lua
# a table whose __call is itself: Lua follows the chain in C without a VM instruction
printf 'local t = {}\nsetmetatable(t, {__call = t})\n' >call1.lua
expect "__call a table" 1 "call1.lua:2: setmetatable: '__call' must be a function, got table" call1.lua
printf 'local t = setmetatable({}, {})\ngetmetatable(t).__call = t\nt()\n' >call2.lua
expect "__call set afterwards" 1 "call2.lua:3: attempt to call a table value (local 't')" call2.lua
# the sandbox's own metatables cannot be changed: strings', the globals', the element handles'
printf 'getmetatable("").__call = "x"\nlocal s = "x"\ns()\n' >call3.lua
expect "string metatable" 1 "call3.lua:3: attempt to call a string value (local 's')" call3.lua
printf 'local b = body{name = "b", dofs = {"x"}, mass = 1}\nprint(getmetatable(b))\ngetmetatable(b).__gc = print\n' >hmt.lua
expect "handle metatable" 1 "hmt.lua:3: attempt to index a string value" hmt.lua
printf 'print(getmetatable(_G))\nsetmetatable(_G, nil)\n' >gmt.lua
expect "globals metatable" 1 "gmt.lua:2: cannot change a protected metatable" gmt.lua
# what still works: classes, getmetatable giving the table given, a protected metatable
cat >cls.lua <<EOF
local C = {}
C.__index = C
C.__tostring = function(s) return "C(" .. s.x .. ")" end
function C.new(x) return setmetatable({x = x}, C) end
function C:get() return self.x end
local a = C.new(3)
assert(getmetatable(a) == C and a:get() == 3 and tostring(a) == "C(3)")
assert(getmetatable("").__index == string and ("x"):rep(3) == "xxx")
setmetatable(a, nil)
assert(getmetatable(a) == nil)
local p = setmetatable({}, {__metatable = "locked"})
assert(getmetatable(p) == "locked" and not pcall(setmetatable, p, {}))
assert(load("return x", "c", "t", {x = 5})() == 5)
$TAIL
EOF
if "$HERTZ" check cls.lua >/dev/null 2>"$work/err"; then ok "classes and metatables still work"; else bad "cls.lua: $(cat "$work/err")"; fi
printf 'local x = coroutine.create(print)\n' >co.lua
expect "no coroutines" 1 "co.lua:1: 'coroutine' is not defined (element types: *" co.lua
printf 'local f, m = load("return 1", "x", "b")\nassert(not f)\nerror(m, 0)\n' >bin1.lua
expect "load mode b" 1 "load: binary chunks are not available in the sandbox (mode must include 't')" bin1.lua
printf 'local f, m = load("\\27Lua")\nassert(not f)\nerror(m, 0)\n' >bin2.lua
expect "a binary chunk" 1 "attempt to load a binary chunk (mode is 't')" bin2.lua
printf 'local f = load("error(1)", "=x.lua:9: forged\\nline")\n' >chunk.lua
expect "chunk name with a line break" 1 "chunk.lua:1: load: the chunk name has a control character" chunk.lua

# ---- strings with NUL bytes, names, reserved channel names --------------------------------------
mkdir -p tree/lib tree/m
echo 'return {x = 1}' >tree/lib/bearings.lua
echo 'return {evil = 1}' >tree/lib/other.lua
printf 'local m = require "bearings\\0../other"\n' >tree/m/req_nul.lua
expect "require with a NUL" 1 "tree/m/req_nul.lua:1: require: 'bearings\\x00../other' is not a module name (letters, digits, '_', and '.' between them; at most 128 bytes)" tree/m/req_nul.lua
printf 'local m = require "bearings"\nassert(m.x == 1)\n%s\n' "$TAIL" >tree/m/req_ok.lua
if "$HERTZ" check tree/m/req_ok.lua >/dev/null 2>&1; then ok "require from the tree's lib/"; else bad "require from the tree"; fi
ln -s /etc/hostname tree/lib/link.lua
printf 'require "link"\n' >tree/m/req_link.lua
expect "require through a link out of lib/" 1 "tree/m/req_link.lua:1: require: $work/tree/lib/link.lua resolves outside the library folder $work/tree/lib" tree/m/req_link.lua
# a model outside any tree: the message names the folders searched and how to add one
mkdir -p lone
printf 'require "nosuch"\n' >lone/m.lua
env -u HERTZ_LUA_PATH "$HERTZ" check lone/m.lua 2>"$work/err"
if grep -qF "lone/m.lua:1: require: no module 'nosuch': nosuch.lua is not in " "$work/err" &&
   grep -qF "(HERTZ_LUA_PATH is not set); put it in a lib/ folder beside or above the model file, or add its folder to HERTZ_LUA_PATH (folders separated by ':')" "$work/err"; then
  ok "require: the message says where and how"
else bad "require message: $(cat "$work/err")"; fi
printf 'local m = require "bearings"\nassert(m.x == 1)\n%s\n' "$TAIL" >lone/uses.lua
if HERTZ_LUA_PATH="$work/nowhere:$work/tree/lib" "$HERTZ" check lone/uses.lua >/dev/null 2>&1; then
  ok "HERTZ_LUA_PATH adds a library folder"
else bad "HERTZ_LUA_PATH: $(HERTZ_LUA_PATH="$work/tree/lib" "$HERTZ" check lone/uses.lua 2>&1 | tail -1)"; fi
HERTZ_LUA_PATH="$work/nowhere" "$HERTZ" check lone/m.lua 2>"$work/err"
grep -qF "is not in $work/nowhere" "$work/err" && ok "HERTZ_LUA_PATH in the message" || bad "HERTZ_LUA_PATH message: $(cat "$work/err")"

names=(
  "channel t|channel{name = \"t\", dof = b.x}|channel name 't' is reserved for the time column of the data files: name the channel differently"
  "empty channel|channel{name = \"\", dof = b.x}|channel name '': a name cannot be empty"
  "channel string form t|channel(\"t\")|channel name 't' is reserved for the time column of the data files: name the channel differently"
  "channel with a space|channel{name = \"a b\", dof = b.x}|channel name 'a b': character 2 (' ') is not allowed (names are letters, digits, '_', '-', '.' and ':', starting with a letter, a digit or '_')"
  "channel with a NUL|channel{name = \"x\\0y\", dof = b.x}|channel name 'x\\x00y': character 2 ('\\x00') is not allowed (names are letters, digits, '_', '-', '.' and ':', starting with a letter, a digit or '_')"
  "channel starting with -|channel{name = \"-x\", dof = b.x}|channel name '-x': character 1 ('-') is not allowed first (names are letters, digits, '_', '-', '.' and ':', starting with a letter, a digit or '_')"
  "channel of 129 bytes|channel{name = string.rep(\"a\", 129), dof = b.x}|channel name 'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa...': 129 bytes, the limit is 128"
  "model name with a quote|model \"x\\\"\\nsystem 'touch pwned'\"|model name 'x\"\\x0Asystem \\x27touch pwned\\x27': character 2 ('\"') is not allowed (names are letters, digits, '_', '-', '.' and ':', starting with a letter, a digit or '_')"
  "element name with a dot|spring{name = \"k.1\", a = b.x, k = 1}|spring: element name 'k.1': character 2 ('.') is not allowed (names are letters, digits, '_' and '-', starting with a letter, a digit or '_')"
  "DOF name with a NUL|body{name = \"c\", dofs = {\"x\\0\"}, mass = 1}|element 'c' (body): parameter 'dofs'[1] 'x\\x00': character 2 ('\\x00') is not allowed (names are letters, digits, '_' and '-', starting with a letter, a digit or '_')"
  "param name with =|param{name = \"a=b\", default = 1}|param name 'a=b': character 2 ('=') is not allowed (names are letters, digits, '_', '-', '.' and ':', starting with a letter, a digit or '_')"
  "param choice with a bar|param{name = \"p\", default = \"a\", choices = {\"a\", \"b\\124c\"}}|param 'p': choice 2 is empty or has a '|'"
  "DOF reference with a NUL|spring{a = \"b.x\\0junk\", k = 1}|a DOF or element name 'b.x\\x00junk': the string has a NUL byte (at byte 4)"
  "enum with a NUL|channel{dof = b.x, quantity = \"velocity\\0x\"}|channel: quantity 'velocity\\x00x': the string has a NUL byte (at byte 9)"
  "simulation start with a NUL|simulation{start = \"static\\0\"}|simulation: start 'static\\x00': the string has a NUL byte (at byte 7)"
  "handle name with a NUL|b.__name = \"b\\0z\"; spring{a = b.x, k = 1}|an element handle's name 'b\\x00z': the string has a NUL byte (at byte 2)"
  "unknown key with a NUL|simulation{[\"fs\\0x\"] = 5}|simulation 'fs\\x00x': the string has a NUL byte (at byte 3)"
)
i=0
for entry in "${names[@]}"; do
  what=${entry%%|*}
  rest=${entry#*|}
  line=${rest%%|*}
  want=${rest#*|}
  i=$((i + 1))
  printf 'local b = body{name = "b", dofs = {"x"}, mass = 1}\nspring{a = b.x, k = 1}\n%s\n' "$line" >"nm$i.lua"
  expect "$what" 1 "nm$i.lua:3: $want" "nm$i.lua"
done
# a file stem that is not a name gives a default name that is one
printf '%s\n' "$TAIL" >"my rig (v2).lua"
"$HERTZ" run "my rig (v2).lua" --t-end 0.01 --fs 100 --out "$work/stem.csv" >/dev/null 2>&1
grep -q "name: my_rig__v2_" "$work/stem.csv.yaml" && ok "default model name from the stem" || bad "stem name: $(grep 'name:' "$work/stem.csv.yaml" | head -1)"

# ---- non-finite numbers ---------------------------------------------------------------------------
nums=(
  "initial disp NaN|initial{dof = b.x, disp = 0/0}|initial: 'disp' must be a finite number, got nan"
  "initial vel inf|initial{dof = b.x, vel = 1/0}|initial: 'vel' must be a finite number, got inf"
  "simulation t_end inf|simulation{t_end = 1/0}|simulation: 't_end' must be a finite number, got inf"
  "simulation fs NaN|simulation{fs = 0/0}|simulation: 'fs' must be a finite number, got nan"
  "param default NaN|param{name = \"p\", default = 0/0}|param 'p': 'default' must be a finite number, got nan"
  "param min NaN|param{name = \"p\", default = 1, min = 0/0}|param 'p': 'min' must be a finite number, got nan"
  "rpm of inf|local w = rpm(1/0)|rpm: the argument must be a finite number, got inf"
  "mm of NaN|local w = mm(0/0)|mm: the argument must be a finite number, got nan"
  "element number NaN|spring{name = \"k2\", a = b.x, k = 0/0}|element 'k2' (spring): parameter 'k' must be a finite number, got nan"
)
for entry in "${nums[@]}"; do
  what=${entry%%|*}
  rest=${entry#*|}
  line=${rest%%|*}
  want=${rest#*|}
  i=$((i + 1))
  printf 'local b = body{name = "b", dofs = {"x"}, mass = 1}\nspring{a = b.x, k = 1}\n%s\n' "$line" >"nm$i.lua"
  expect "$what" 1 "nm$i.lua:3: $want" "nm$i.lua"
done
# infinite bounds are bounds
printf 'local b = body{name = "b", dofs = {"x"}, mass = 1}\nspring{a = b.x, k = param{name = "k", default = 1, min = -math.huge, max = math.huge}}\n' >bounds.lua
"$HERTZ" check bounds.lua >/dev/null 2>&1 && ok "param min/max of +-inf" || bad "bounds.lua: $("$HERTZ" check bounds.lua 2>&1 | tail -1)"

# ---- files that are not model files ---------------------------------------------------------------
mkfifo fifo.lua
expect "a FIFO as model file" 1 "fifo.lua: not a regular file" fifo.lua
printf 'require "fifo"\n' >req/fifo_user.lua
mkfifo req/lib/fifo.lua
expect "a FIFO as module" 1 "req/fifo_user.lua:1: require: $work/req/lib/fifo.lua: not a regular file" req/fifo_user.lua
finish

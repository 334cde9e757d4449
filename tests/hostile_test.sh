#!/usr/bin/env bash
# Hostile inputs: model, sweep, sidecar and data files written to break hertz.  Each must give
# one clear error naming the limit (and how to raise it), the right exit code, and write nothing.
#   usage: hostile_test.sh HERTZ SOURCE_DIR
set -u
HERTZ=$(realpath "$1")
SRC=$(realpath "$2")
. "$(dirname "$0")/test_lib.sh"
# the inputs name their models by relative path: run from a copy
cp -r "$SRC/tests/hostile" "$work/h"
cd "$work/h" || exit 1
# ASan reserves terabytes of address space: the memory ceiling below only applies without it
asan=0
grep -q "__asan_init" "$HERTZ" && asan=1

# expect NAME WANT_RC MESSAGE [VAR=VALUE...] -- ARGS...   (everything written goes to out*)
expect() {
  local name=$1 want_rc=$2 want=$3
  shift 3
  local envs=()
  while [ "$1" != "--" ]; do envs+=("$1"); shift; done
  shift
  rm -rf "$work"/out*
  env "${envs[@]}" timeout 60 "$HERTZ" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  if [ "$rc" -ne "$want_rc" ]; then
    bad "$name: exit $rc, want $want_rc ($(head -c 300 "$work/stderr"))"
  elif ! grep -qF -- "$want" "$work/stderr"; then
    bad "$name: message '$(grep 'error' "$work/stderr" | head -1)' lacks '$want'"
  elif [ "$(grep -c 'hertz: error\|^hertz [a-z]*:' "$work/stderr")" -ne 1 ]; then
    bad "$name: not exactly one error line: $(head -c 300 "$work/stderr")"
  elif ls -d "$work"/out* >/dev/null 2>&1; then
    bad "$name: left files behind: $(ls -d "$work"/out*)"
  else
    ok "$name -> $(grep 'error\|^hertz [a-z]*:' "$work/stderr" | head -1 | cut -c1-150)"
  fi
}
O="--out $work/out.csv"
M=$SRC/models/examples/two_mass.lua

# ---- the Lua sandbox: C functions that ran without limit --------------------------------------
expect "__len of 2^30 records" 1 "lua_records_len.lua:4: element 'ball_bearing_1' (ball_bearing): parameter 'defects': a list of 1073741824 entries (the limit is 10000000; raise it with HERTZ_MAX_LIST)" -- check lua_records_len.lua
expect "string.rep of maxinteger" 1 "lua_rep_hang.lua:1: string.rep: 9223372036854775807 copies of 0 bytes exceed the model's memory limit (256 MiB; raise it with HERTZ_LUA_MEMORY_MB)" -- check lua_rep_hang.lua
expect "backtracking pattern" 1 "lua_pattern_backtrack.lua:4: string.find: the pattern 'a-a-a-a-a-a-a-a-b' on a string of 40 bytes could take ~1.9e+16 matching steps" -- check lua_pattern_backtrack.lua
expect "table.move over 2^50" 1 "lua_table_move.lua:3: table.move: 1125899906842624 entries exceed the limit of 10000000 (raise it with HERTZ_MAX_LIST)" -- check lua_table_move.lua
expect "table.insert with a fake __len" 1 "lua_table_insert_len.lua:4: table.insert: 1099511627776 entries exceed the limit of 10000000" -- check lua_table_insert_len.lua
expect "choices with a fake __len" 1 "lua_choices_len.lua:4: param: choices: a list of 1099511627776 entries" -- check lua_choices_len.lua
expect "wall clock covers C calls" 1 "lua_rep_clock.lua:3: time limit exceeded (1 s of wall clock; raise it with HERTZ_LUA_SECONDS)" HERTZ_LUA_SECONDS=1 -- check lua_rep_clock.lua
expect "C-side copies count as memory" 1 "lua_c_memory.lua:9: the model exceeded its memory limit (32 MiB) with what it asks the engine to allocate; raise it with HERTZ_LUA_MEMORY_MB" HERTZ_LUA_MEMORY_MB=32 -- check lua_c_memory.lua
expect "elements limit" 1 "dofN.lua:3: body: the model has more than 100 elements (the limit; raise it with HERTZ_MAX_ELEMENTS)" HERTZ_MAX_ELEMENTS=100 -- check dofN.lua
expect "channels limit" 1 "channel: the model has more than 2 channels (the limit; raise it with HERTZ_MAX_CHANNELS)" HERTZ_MAX_CHANNELS=2 -- run "$M" $O
expect "comma in a channel name" 1 "channel_comma.lua:5: channel name 'x,y': character 2 (',') is not allowed" -- run channel_comma.lua $O
expect "model memory: element tables" 1 "gear_tables_many.lua:8: element 'mesh2' (gear_mesh): its tables (37.09 MiB) would exceed the model's memory budget of 200 MiB, of which 166.9 MiB is taken (raise it with HERTZ_MAX_MODEL_MB)" HERTZ_MAX_MODEL_MB=200 -- check gear_tables_many.lua
expect "model memory: the Jacobian pattern" 1 "the Jacobian pattern (" HERTZ_MAX_MODEL_MB=1 -- check dofN.lua --set n=30000
expect "gear table of coprime teeth" 1 "parameter 'table_points': the stiffness table would have 8.17e+10 entries (9972939 teeth x 4096 points x 2 pairs; at most 2e7)" -- check gear_coprime_spall.lua
# the limits are limits, not bans: raised, the same files get further
HERTZ_MAX_ELEMENTS=100000 "$HERTZ" check dofN.lua >/dev/null 2>&1 && ok "HERTZ_MAX_ELEMENTS raised: dofN.lua passes" || bad "HERTZ_MAX_ELEMENTS=100000 check dofN.lua failed"

# ---- runs: samples, options ------------------------------------------------------------------
expect "sidecar asking 10^9 samples" 1 "t_end 1 s at fs 1e+09 Hz asks for 1e+09 samples of 1 channels (1.526e+04 MiB), above the limit of 4096 MiB (raise it with HERTZ_MAX_OUTPUT_MB)" -- run --from sidecar_big_fs.yaml $O
expect "--t-end 1e12 --fs 1e9" 1 "asks for 1e+21 samples of 4 channels" -- run "$M" --t-end 1e12 --fs 1e9 $O
expect "--fs -5" 1 "fs must be > 0 Hz, got -5" -- run "$M" --fs -5 $O
expect "--t-end -1" 1 "t_end must be > 0 s, got -1" -- run "$M" --t-end -1 $O
expect "--settle -1" 1 "settle must be >= 0 s, got -1" -- run "$M" --settle -1 $O
expect "--rtol -1" 1 "rtol must be in (0, 1), got -1" -- run "$M" --rtol -1 $O
expect "--max-steps 1e300" 1 "--max-steps expects a whole number >= 1, got '1e300'" -- run "$M" --max-steps 1e300 $O
expect "no sample at all" 1 "t_end 1e-09 s at fs 2000 Hz gives no sample" -- run "$M" --t-end 1e-9 $O
expect "settle of 10^12 intervals" 1 "settle 1e+06 s at fs 1e+06 Hz is 1e+12 output intervals" -- run "$M" --settle 1e6 --fs 1e6 --t-end 1e-3 $O
expect "output limit lowered" 1 "above the limit of 1 MiB (raise it with HERTZ_MAX_OUTPUT_MB)" HERTZ_MAX_OUTPUT_MB=1 -- run "$M" --t-end 100 $O

# ---- sweeps ------------------------------------------------------------------------------------
expect "10^8 cases from two lines" 1 "sweep_cases.yaml:4:3: the sweep has 1e+08 cases, above the limit of 1000000 (raise it with HERTZ_MAX_CASES)" -- sweep sweep_cases.yaml --dry-run --out "$work/out_s"
expect "duplicate key in set" 1 "sweep_dup_set.yaml:6:3: 'k' appears twice in set (first on line 4)" -- sweep sweep_dup_set.yaml --dry-run --out "$work/out_s"
expect "seed -1" 1 "sweep_seed_negative.yaml:2:7: seed must be a whole number in [0, 2^53], got -1" -- sweep sweep_seed_negative.yaml --dry-run --out "$work/out_s"
expect "count 1e300" 1 "sweep_count_huge.yaml:3:35: axis 'k': uniform needs 'count' (a whole number from 1 to 100000)" -- sweep sweep_count_huge.yaml --dry-run --out "$work/out_s"
expect "overrides limit" 1 "sweep_overrides.yaml:7:3: 3 entries in set and axes, above the limit of 2 (raise it with HERTZ_MAX_OVERRIDES)" HERTZ_MAX_OVERRIDES=2 -- sweep sweep_overrides.yaml --dry-run --out "$work/out_s"

# ---- data files ------------------------------------------------------------------------------
expect "truncated NPY header" 3 "npy_truncated.npy: expected a 2-D float64 array ('<f8')" -- analyze npy_truncated.npy --channel t
expect "negative NPY shape" 3 "npy_negative_shape.npy: bad NPY shape (expected (rows, columns))" -- analyze npy_negative_shape.npy --channel t
expect "overflowing NPY shape" 1 "npy_shape_overflow.npy: an NPY array of 4611686018427387904 x 4 values exceeds the limit of 4096 MiB (raise it with HERTZ_MAX_DATA_MB)" -- analyze npy_shape_overflow.npy --channel t
expect "NPY data shorter than its shape" 3 "npy_short_data.npy: truncated NPY data (32 bytes of data, the header announces 1600)" -- analyze npy_short_data.npy --channel t
expect "1-D NPY" 3 "npy_1d.npy: expected a 2-D array, got 1 dimensions" -- analyze npy_1d.npy --channel t
seq -f 'c%g' -s, 1000000 >"$work/wide.csv"
expect "CSV with 10^6 columns" 1 "wide.csv: more than 100000 columns, above the limit of 100000 (raise it with HERTZ_MAX_COLUMNS)" -- analyze "$work/wide.csv" --channel c1
# raised, the wide header costs its names, not 10^6 x 4096 doubles (32 GB) up front
if [ $asan -eq 0 ]; then
  (ulimit -v 1000000; HERTZ_MAX_COLUMNS=2000000 "$HERTZ" analyze "$work/wide.csv" --channel c2 >/dev/null 2>"$work/err")
  if grep -q "too few samples" "$work/err"; then ok "10^6 columns in 1 GB of address space"; else bad "wide CSV: $(cat "$work/err")"; fi
fi
expect "--harmonics 1e9" 1 "--harmonics expects a whole number from 1 to 1000, got '1e9'" -- analyze npy_1d.npy --channel t --harmonics 1e9
printf 't,x\n0,1\n0,2\n0,3\n' >"$work/flat.csv"
expect "time column not increasing" 1 "flat.csv: the first column (time) does not increase: t = 0, 0" -- analyze "$work/flat.csv" --channel x

finish

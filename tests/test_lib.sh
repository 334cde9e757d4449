# test_lib.sh — what hertz's shell tests share: a scratch folder removed on exit, the pass/fail
# counters and the closing "N passed, N failed" line.  Source it; call finish last.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "  ok  $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }
finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}

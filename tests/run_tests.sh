#!/bin/sh
# Run every test program in BUILD/tests and every tests/*.sh, count PASS/FAIL
# lines, and close with the plain line "N passed, N failed".
build=${1:-build}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
for t in "$build"/tests/test_*; do
  [ -x "$t" ] || continue
  echo "== $(basename "$t")"
  start=$(date +%s)
  if ! "$t" >"$log" 2>&1; then status=1; fi
  cat "$log"
  grep -q '^\(PASS\|FAIL\) ' "$log" || { echo "FAIL $(basename "$t"): printed no check"; }
  echo "   ($(( $(date +%s) - start )) s)"
  cat "$log" >> "$log.all"
done
scripts="tests/*.sh"
# long or known-short validations only under make validate
if [ -n "${DS_VALIDATE:-}" ]; then
  for f in tests/validate/*.sh; do [ -f "$f" ] && scripts="$scripts $f"; done
fi
for s in $scripts; do
  case "$s" in tests/run_tests.sh) continue ;; esac
  # the long scene runs are left out of the quick (sanitizer) pass
  if [ -n "${DS_TEST_QUICK:-}" ]; then
    case "$s" in tests/rigid_caps.sh|tests/sheet_protocols.sh) echo "== $(basename "$s") (skipped in the quick pass)"; continue ;; esac
  fi
  echo "== $(basename "$s")"
  if ! BUILD="$build" sh "$s" >"$log" 2>&1; then status=1; fi
  cat "$log"
  cat "$log" >> "$log.all"
done
touch "$log.all"
npass=$(grep -c '^PASS ' "$log.all")
nfail=$(grep -c '^FAIL ' "$log.all")
rm -f "$log.all"
[ "$nfail" -gt 0 ] && status=1
echo "$npass passed, $nfail failed"
exit $status

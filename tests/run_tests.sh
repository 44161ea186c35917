#!/bin/sh
# Run every test program BUILD/tests/test_* and every script tests/*.sh
# (tests/validate/*.sh too under DS_VALIDATE), count the lines starting
# "PASS " / "FAIL " and close with the plain line "N passed, N failed"; the
# exit status is 0 only if nothing failed.
#
# A test cannot pass by saying nothing: besides its own FAIL lines, each of
# these is a FAIL line of its own, counted like any other:
#   - it printed no PASS/FAIL line at all ("printed no check");
#   - it exited with a non-zero status and printed no FAIL line;
#   - it was killed by a signal (a crash: SIGSEGV, SIGABRT of a sanitizer ...);
#   - it ran longer than DS_TEST_TIMEOUT seconds, if that is set (a hang;
#     default none: the machine is shared and a wall-time limit would be a
#     timing threshold in make test -- CI's own limit catches hangs);
#   - a script wrote to stderr: a helper command of it failed (awk dividing
#     by an empty field, a missing file, a program's error line that the
#     script did not capture), so a check it meant to print may be missing.
# tests/harness_selftest.sh checks these rules on fake tests.
#
# DS_TESTS_DIR (default tests) is the script directory (the self-test points
# it at a temporary one); DS_TEST_QUICK leaves out the long scene scripts.
build=${1:-build}
tdir=${DS_TESTS_DIR:-tests}
limit=${DS_TEST_TIMEOUT:-0}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
all="$work/all"
: > "$all"

# judge NAME RC STDERR_COUNTS: append the verdict lines the output in
# $work/out lacks, print everything, add it to the tally.
judge() {
  name=$1 rc=$2 strict=$3
  if [ "$limit" != 0 ] && [ "$rc" -eq 124 ]; then
    echo "FAIL $name: timed out after $limit s (DS_TEST_TIMEOUT; a hang?)" >> "$work/out"
  elif [ "$rc" -gt 128 ]; then
    echo "FAIL $name: crashed (killed by signal $((rc - 128)))" >> "$work/out"
  elif [ "$rc" -ne 0 ] && ! grep -q '^FAIL ' "$work/out"; then
    echo "FAIL $name: exit status $rc but no failing check printed" >> "$work/out"
  fi
  if [ "$strict" -eq 1 ] && [ -s "$work/err" ]; then
    echo "FAIL $name: wrote to stderr (a helper command failed?): $(head -n 1 "$work/err")" >> "$work/out"
  fi
  if ! grep -q '^\(PASS\|FAIL\) ' "$work/out"; then
    echo "FAIL $name: printed no check" >> "$work/out"
  fi
  cat "$work/err" "$work/out"
  cat "$work/out" >> "$all"
}

for t in "$build"/tests/test_*; do
  [ -f "$t" ] && [ -x "$t" ] || continue
  name=$(basename "$t")
  echo "== $name"
  start=$(date +%s)
  timeout "$limit" "$t" > "$work/out" 2> "$work/err" # limit 0: none
  judge "$name" $? 0
  echo "   ($(( $(date +%s) - start )) s)"
done

scripts=$(ls "$tdir"/*.sh 2>/dev/null)
# long validations only under make validate
if [ -n "${DS_VALIDATE:-}" ]; then
  scripts="$scripts $(ls "$tdir"/validate/*.sh 2>/dev/null)"
fi
for s in $scripts; do
  name=$(basename "$s")
  case "$name" in run_tests.sh) continue ;; esac
  # the long scene runs are left out of the quick (sanitizer) pass
  if [ -n "${DS_TEST_QUICK:-}" ]; then
    case "$name" in rigid_caps.sh|sheet_protocols.sh|rigid_equilibria.sh|resume_kill.sh)
      echo "== $name (skipped in the quick pass)"; continue ;; esac
  fi
  echo "== $name"
  start=$(date +%s)
  BUILD="$build" timeout "$limit" sh "$s" > "$work/out" 2> "$work/err" # limit 0: none
  judge "$name" $? 1
  echo "   ($(( $(date +%s) - start )) s)"
done

npass=$(grep -c '^PASS ' "$all")
nfail=$(grep -c '^FAIL ' "$all")
echo "$npass passed, $nfail failed"
[ "$nfail" -eq 0 ] && [ "$npass" -gt 0 ]

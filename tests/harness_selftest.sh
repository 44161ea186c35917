#!/bin/sh
# The harness cannot lie (tests/run_tests.sh): run it on fake test programs
# and scripts in a temporary tree and require its count and its exit status.
#   silent_binary  a test program that exits 0 and checks nothing -> 0 passed, 1 failed, exit != 0
#   silent_script  a script that prints nothing                     -> 0 passed, 1 failed
#   helper_fails   a script with a PASS line whose helper command (sed on
#                  a summary that is not there) fails, so its second
#                  check is never printed; the script exits 0         -> 1 passed, 1 failed
#   crash          a program that prints PASS and dies of SIGSEGV   -> 1 passed, 1 failed
#   exit_status    a program that prints PASS and exits 1           -> 1 passed, 1 failed
#   hang           a program that never ends (DS_TEST_TIMEOUT=2)    -> 0 passed, 1 failed
#   all_good       one passing program, one passing script         -> 2 passed, 0 failed, exit 0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
harness=$(pwd)/tests/run_tests.sh

# case NAME WANT_LINE WANT_STATUS(0|1): build the tree with mk_* first.
fresh() { rm -rf "$tmp/c"; mkdir -p "$tmp/c/build/tests" "$tmp/c/tests"; }
prog() { # name body
  printf '#!/bin/sh\n%s\n' "$2" > "$tmp/c/build/tests/$1"
  chmod +x "$tmp/c/build/tests/$1"
}
script() { printf '%s\n' "$2" > "$tmp/c/tests/$1"; }
expect() { # name "N passed, N failed" want_status
  (cd "$tmp/c" && DS_TESTS_DIR=tests DS_TEST_TIMEOUT=${TMO:-60} sh "$harness" build > out 2>&1)
  rc=$?
  last=$(tail -n 1 "$tmp/c/out")
  if [ "$3" -eq 0 ]; then okrc=$([ $rc -eq 0 ] && echo 1); else okrc=$([ $rc -ne 0 ] && echo 1); fi
  if [ "$2" = "$last" ] && [ -n "$okrc" ]; then
    echo "PASS harness_selftest_$1: harness says '$last', exit $rc"
  else
    echo "FAIL harness_selftest_$1: harness says '$last', exit $rc (want '$2', exit $([ "$3" -eq 0 ] && echo 0 || echo 'non-zero'))"
  fi
}

fresh; prog test_silent 'exit 0'
expect silent_binary "0 passed, 1 failed" 1

fresh; script silent.sh 'true'
expect silent_script "0 passed, 1 failed" 1

fresh; script helper.sh 'echo "PASS fake_first: ok"
r=$(sed -n "s/.*\"h\": *//p" /nonexistent/summary.json)
[ -n "$r" ] && echo "PASS fake_h: h = $r"
true'
expect helper_fails "1 passed, 1 failed" 1

fresh; prog test_crash 'echo "PASS fake_before_crash: ok"; kill -SEGV $$'
expect crash "1 passed, 1 failed" 1

fresh; prog test_status 'echo "PASS fake_before_exit: ok"; exit 1'
expect exit_status "1 passed, 1 failed" 1

fresh; prog test_hang 'sleep 30'
TMO=2 expect hang "0 passed, 1 failed" 1

fresh; prog test_good 'echo "PASS fake_good: ok"'; script good.sh 'echo "PASS fake_good_script: ok"'
expect all_good "2 passed, 0 failed" 0

#!/bin/sh
# Replay the fuzzing findings (tests/corpus/<target>/, from make fuzz) and the
# fuzzers' seeds through the fuzz targets built without libFuzzer
# (BUILD/fuzz/replay_msh, replay_params; under make asan with ASan+UBSan):
# every input must be handled -- exit 0, no crash, no sanitizer report.
build=${BUILD:-build}
for t in msh params; do
  bin="$build/fuzz/replay_$t"
  case $t in msh) seeds="tests/data/bad/*.msh tests/data/*.msh" ;; params) seeds="fuzz/seeds/params/*" ;; esac
  files=$(ls tests/corpus/$t/* $seeds 2>/dev/null | grep -v README)
  n=$(echo "$files" | grep -c .)
  found=$(ls tests/corpus/$t 2>/dev/null | grep -vc README)
  if [ ! -x "$bin" ]; then echo "FAIL corpus_replay_$t: $bin not built"; continue; fi
  timeout 300 "$bin" $files > /dev/null 2> "$build/fuzz/replay_$t.err"
  rc=$?
  [ $rc -eq 0 ] && [ ! -s "$build/fuzz/replay_$t.err" ] && ok=PASS || ok=FAIL
  echo "$ok corpus_replay_$t: $n inputs ($found fuzzing findings in tests/corpus/$t/) handled, exit $rc $(head -c 200 "$build/fuzz/replay_$t.err")"
done

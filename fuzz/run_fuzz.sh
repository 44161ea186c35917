#!/bin/sh
# fuzz/run_fuzz.sh BUILD SECONDS NAME SEEDS [NAME SEEDS ...] -- run each
# libFuzzer target BUILD/fuzz_NAME for SECONDS (one job, one process) from a
# scratch corpus seeded with SEEDS; crash-, leak-, timeout- and oom- inputs
# land in tests/corpus/NAME/, which make test replays.  Prints one summary
# line per target: executions, rate, coverage, findings.
build=$1; secs=$2; shift 2
status=0
while [ $# -ge 2 ]; do
  name=$1; seeds=$2; shift 2
  work=$(mktemp -d)
  mkdir -p "tests/corpus/$name" "$work/seeds" "$work/corpus"
  for f in $seeds; do if [ -d "$f" ]; then cp "$f"/* "$work/seeds/"; else cp "$f" "$work/seeds/"; fi; done
  before=$(ls "tests/corpus/$name" | wc -l)
  "$build/fuzz_$name" -max_total_time="$secs" -timeout=5 -rss_limit_mb=1024 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="tests/corpus/$name/" "$work/corpus" "$work/seeds" > "$work.log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work.log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work.log")
  cov=$(grep -o 'cov: [0-9]*' "$work.log" | tail -1)
  found=$(( $(ls "tests/corpus/$name" | wc -l) - before ))
  echo "fuzz $name: ${secs} s, ${runs:-?} executions (${rate:-?}/s), $cov, corpus $(ls "$work/corpus" | wc -l) inputs, $found new crash/hang inputs in tests/corpus/$name/ (libFuzzer exit $rc)"
  [ "$found" -gt 0 ] && { grep -m 3 'ERROR\|SUMMARY\|deadly\|timeout' "$work.log"; status=1; }
  rm -rf "$work" "$work.log"
done
exit $status

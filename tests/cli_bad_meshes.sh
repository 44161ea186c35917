#!/bin/sh
# Every malformed mesh in tests/data/bad given to the program: exit status 2
# and exactly one line on stderr naming the file (issue: BEM core).
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in tests/data/bad/*.msh; do
  "$bin" run --model 3d --protocol rigid --drop-mesh "$f" --quiet --out "$tmp/o" > /dev/null 2> "$tmp/err"
  rc=$?
  n=$(wc -l < "$tmp/err")
  if [ $rc -eq 2 ] && [ "$n" -eq 1 ] && grep -q "$f" "$tmp/err"; then ok=PASS; else ok=FAIL; fi
  echo "$ok cli_bad_mesh_$(basename "$f" .msh): exit $rc, $n line: $(head -1 "$tmp/err")"
done

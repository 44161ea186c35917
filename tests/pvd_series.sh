#!/bin/sh
# The ParaView collections of a run (drop.pvd, sheet.pvd): every frame on
# disk is listed once with its time, times increase, the final shape comes
# last, and the first frames' times are those of the steps in series.csv
# (frame 0 at t = 0).  A short clamped run on the coarse meshes.
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" run --protocol clamped --mesh coarse --t-end 0.02 --quiet --out "$tmp/o"
rc=$?
for p in drop sheet; do
  f="$tmp/o/$p.pvd"
  nvtu=$(ls "$tmp/o" | grep -c "^${p}_[0-9]*\.vtu$")
  nlist=$(grep -c "file=\"${p}_[0-9]*\.vtu\"" "$f" 2>/dev/null)
  last=$(grep '<DataSet' "$f" 2>/dev/null | tail -1 | sed 's/.*file="\([^"]*\)".*/\1/')
  mono=$(sed -n 's/.*timestep="\([^"]*\)".*/\1/p' "$f" 2>/dev/null |
         awk 'NR == 1 { ok = ($1 == 0) } NR > 1 && $1 <= prev { ok = 0 } { prev = $1 } END { print ok + 0 }')
  t1=$(sed -n 's/.*timestep="\([^"]*\)".*file="'$p'_0001.vtu".*/\1/p' "$f" 2>/dev/null)
  s1=$(sed -n 2p "$tmp/o/series.csv" | cut -d, -f1)
  if [ $rc -eq 0 ] && [ "$nvtu" -gt 2 ] && [ "$nlist" -eq "$nvtu" ] && [ "$mono" = 1 ] &&
     grep -q '</VTKFile>' "$f" && [ "$t1" = "$s1" ] &&
     { [ "$last" = "${p}_final.vtu" ] || [ "$last" = "$(ls "$tmp/o" | grep "^${p}_[0-9]*\.vtu$" | tail -1)" ]; }; then
    ok=PASS
  else
    ok=FAIL
  fi
  echo "$ok pvd_lists_${p}_frames: exit $rc, $nlist of $nvtu frames listed, times increasing from 0: $mono, frame 1 at t=$t1 (series $s1), last $last"
done

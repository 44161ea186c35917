#!/bin/sh
# A run that goes wrong stops with exit status 3 and one diagnostic line,
# keeps the last good state, and leaves no half-written file: explicit Euler
# far beyond its capillary limit (~1.27 eta h) on the rigid substrate.
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" run --model 3d --protocol rigid --theta-eq 80 --scheme explicit --dt 0.005 --t-end 0.1 --quiet \
  --out "$tmp/o" 2> "$tmp/err"
rc=$?
lines=$(wc -l < "$tmp/err")
msg=$(head -1 "$tmp/err")
[ $rc -eq 3 ] && [ "$lines" -eq 1 ] && ok=PASS || ok=FAIL
echo "$ok explicit_step_too_large_exits_3: exit $rc, $lines line(s): $msg"
st=$(grep -o '"status": *"[^"]*"' "$tmp/o/summary.json" 2>/dev/null)
left=$(ls -a "$tmp/o" | grep -c '\.tmp')
[ -n "$st" ] && [ -f "$tmp/o/drop_final.vtu" ] && [ "$left" -eq 0 ] && ok=PASS || ok=FAIL
echo "$ok failed_run_keeps_last_good_state: summary $st, drop_final.vtu present, $left temporary files left"

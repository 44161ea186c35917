#!/bin/sh
# A numerical failure found after the sheet has moved (docs/model.md section 8)
# must leave every file of the run at the same last good state: the clamped
# scene (coarse) with the test hook DS_FAULT_SHEET_NAN_STEP=3 (src/sheet_step.c: the
# sheet step of step 3 puts a NaN into the sheet under the droplet) must stop
# with exit 3 after two good steps, and its summary, series.csv, droplet and
# sheet VTU, stress profile and footprint must be those of a run that simply
# ends after those two steps (--t-end = the failed run's t_final): the same
# bytes, apart from the summary's status/error and wall-time fields.
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
args="--protocol clamped --theta-eq 90 --thickness 0.02 --mesh coarse --threads 1 --quiet"
DS_FAULT_SHEET_NAN_STEP=3 "$bin" run $args --t-end 1 --out "$tmp/fail" 2> "$tmp/err"
rc=$?
s="$tmp/fail/summary.json"
st=$(num steps "$s" 2>/dev/null)
tf=$(num t_final "$s" 2>/dev/null)
msg=$(head -n 1 "$tmp/err")
lines=$(wc -l < "$tmp/err")
case "$msg" in *"non-finite sheet position"*) named=1 ;; *) named=0 ;; esac
[ $rc -eq 3 ] && [ "$lines" -eq 1 ] && [ "$named" -eq 1 ] && [ "${st:-0}" -eq 2 ] && ok=PASS || ok=FAIL
echo "$ok sheet_failure_exits_3: exit $rc after ${st:-?} good steps (t=${tf:-?}), $lines line: $msg"
left=$(ls -a "$tmp/fail" | grep -c '\.tmp')
rows=$(($(wc -l < "$tmp/fail/series.csv" 2>/dev/null || echo 0) - 1))
last_t=$(tail -n 1 "$tmp/fail/series.csv" 2>/dev/null | cut -d, -f1)
[ "$rows" -eq 2 ] && [ "$last_t" = "$tf" ] && [ "$left" -eq 0 ] && ok=PASS || ok=FAIL
echo "$ok sheet_failure_series_ends_at_last_good_step: $rows rows, last t=$last_t (summary t_final $tf), $left temporary files"
if [ -z "$tf" ]; then echo "FAIL sheet_failure_same_state: no t_final in the failed run's summary"; exit 0; fi

"$bin" run $args --t-end "$tf" --out "$tmp/good"
same=0 differ=""
for f in drop_final.vtu sheet_final.vtu series.csv stress_profile.csv footprint.csv; do
  if cmp -s "$tmp/fail/$f" "$tmp/good/$f"; then same=$((same + 1)); else differ="$differ $f"; fi
done
[ "$same" -eq 5 ] && ok=PASS || ok=FAIL
echo "$ok sheet_failure_files_same_state: $same of 5 files (drop and sheet VTU, series, stress profile, footprint) byte-identical to a run ending after step $st${differ:+; differ:$differ}"
# summary: every line but the inputs' t_end, status/error and wall time
strip() { grep -v '"t_end"\|"out_dir"\|"status"\|"error"\|"wall_s"\|"time_per_step_s"\|"factorisations_fresh"\|"solves_reusing_factors"\|"gmres_\|"mixed_\|"rcond"\|"dt_retries"\|"sheet_newton_iterations"\|"sheet_factorizations"\|"sheet_quasi_newton_steps"' "$1"; }
# (solver counters count the failed step's solve too, and rcond is the
# estimate of the last factored matrix, the failed step's: diagnostics of
# the solver, not of the state)
strip "$tmp/fail/summary.json" > "$tmp/a"; strip "$tmp/good/summary.json" > "$tmp/b"
nd=$(diff "$tmp/a" "$tmp/b" | grep -c '^<')
[ "$nd" -eq 0 ] && ok=PASS || ok=FAIL
echo "$ok sheet_failure_summary_same_state: $nd summary fields differ (of $(wc -l < "$tmp/a") lines; t_end, out_dir, status, error, wall time, solver counters, rcond and the failed step's retries (dt_retries) excluded)$( [ "$nd" -gt 0 ] && diff "$tmp/a" "$tmp/b" | grep '^<' | head -3 | tr '\n' ' ')"

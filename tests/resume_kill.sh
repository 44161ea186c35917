#!/bin/sh
# Checkpoint and resume (include/checkpoint.h): a run killed with SIGKILL in
# the middle of a step and resumed from its last checkpoint ends with the
# same summary.json, series.csv and final shape as the same run left alone:
# bitwise, with the thread count fixed (--threads 1), except the wall-time
# fields wall_s and time_per_step_s.  Both runs write into the same path
# (the reference is moved away), so inputs.out_dir agrees too.  Then the
# ring lens (tension protocol) the same way, and the refusals: a resume
# with other inputs, or from a checkpoint of another code version, exits
# with status 2 and one line.
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && kill -9 $pid 2>/dev/null; rm -rf "$tmp"' EXIT
# t_end 0.8: ~20 adaptive steps (include/timestep.h), the adaptive step's state
# in the checkpoint, and time to kill the run between checkpoints
args="run --model 3d --protocol rigid --theta-eq 60 --mesh coarse --t-end 0.8 --threads 1 --quiet"
"$bin" $args --out "$tmp/run" || echo "FAIL resume_reference_run: exit status $?"
mv "$tmp/run" "$tmp/ref"

# kill_mid_run DIR ARGS...: start a checkpointed run into DIR, SIGKILL it
# 0.3 s after its first checkpoint (into a later step); $ck: the checkpoint's
# state line just before the kill, $rc: the run's exit status
kill_mid_run() {
  dir=$1; shift
  "$bin" "$@" --checkpoint-every 5 --out "$dir" &
  pid=$!
  n=0
  while [ $n -lt 600 ] && [ ! -f "$dir/checkpoint.bin" ] && kill -0 $pid 2>/dev/null; do
    sleep 0.1; n=$((n + 1))
  done
  sleep 0.3
  ck=$(grep -a -m 1 '^state ' "$dir/checkpoint.bin" 2>/dev/null)
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  rc=$?
  pid=
}
kill_mid_run "$tmp/run" $args
ck_after=$(grep -a -m 1 '^state ' "$tmp/run/checkpoint.bin" 2>/dev/null)
[ $rc -eq 137 ] && [ ! -f "$tmp/run/summary.json" ] && [ -n "$ck_after" ] && ok=PASS || ok=FAIL
echo "$ok resume_killed_mid_run: exit $rc (137 = SIGKILL), no summary yet, checkpoint '$ck_after' (seen before the kill: '$ck')"

"$bin" run --resume "$tmp/run" 2> "$tmp/err"
rc=$?
for f in summary.json series.csv drop_final.vtu footprint.csv; do
  [ -f "$tmp/run/$f" ] || echo "FAIL resume_output_$f: the resumed run wrote no $f"
done
grep -v '"wall_s"\|"time_per_step_s"' "$tmp/ref/summary.json" > "$tmp/a"
grep -v '"wall_s"\|"time_per_step_s"' "$tmp/run/summary.json" > "$tmp/b" 2>/dev/null
nd=$(diff "$tmp/a" "$tmp/b" | grep -c '^[<>]')
same=0
for f in series.csv drop_final.vtu footprint.csv; do cmp -s "$tmp/ref/$f" "$tmp/run/$f" && same=$((same + 1)); done
steps=$(sed -n 's/.*"steps": *\([0-9]*\).*/\1/p' "$tmp/run/summary.json" | head -1)
[ $rc -eq 0 ] && [ "$nd" -eq 0 ] && [ $same -eq 3 ] && ok=PASS || ok=FAIL
echo "$ok resume_same_result_bitwise: resume exit $rc, summary.json: $nd lines differ from the uninterrupted run (of $(wc -l < "$tmp/a"); wall_s, time_per_step_s left out), $same of 3 of series.csv, drop_final.vtu, footprint.csv identical, $steps steps $(head -n 1 "$tmp/err")$([ "$nd" -gt 0 ] && diff "$tmp/a" "$tmp/b" | grep "^[<>]" | head -4 | tr "\n" " ")"

# the same for the lens with the ring transfer (--contact-transfer ring, the
# tension default): the ring's place is restored from the droplet's line
rargs="run --model 3d --protocol tension --tension 2 --theta-eq 90 --mesh coarse --t-end 0.15 --threads 1 --quiet"
"$bin" $rargs --out "$tmp/rref" || echo "FAIL resume_ring_reference_run: exit status $?"
kill_mid_run "$tmp/rrun" $rargs
krc=$rc
"$bin" run --resume "$tmp/rrun" 2> "$tmp/err"
rc=$?
same=0
for f in series.csv drop_final.vtu sheet_final.vtu footprint.csv; do cmp -s "$tmp/rref/$f" "$tmp/rrun/$f" && same=$((same + 1)); done
[ $krc -eq 137 ] && [ $rc -eq 0 ] && [ $same -eq 4 ] && ok=PASS || ok=FAIL
echo "$ok resume_ring_same_result_bitwise: killed with exit $krc (137 = SIGKILL), resume exit $rc, $same of 4 of series.csv, drop_final.vtu, sheet_final.vtu, footprint.csv identical to the uninterrupted run"

refuses() { # name args...
  name=$1; shift
  "$bin" "$@" > /dev/null 2> "$tmp/err"
  rc=$?
  [ $rc -eq 2 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && ok=PASS || ok=FAIL
  echo "$ok resume_refuses_$name: exit $rc: $(head -n 1 "$tmp/err")"
}
refuses other_inputs run --resume "$tmp/run" --theta-eq 70
mkdir -p "$tmp/old"
sed '2s/^version .*/version 0.0.9+0123456789ab/' "$tmp/run/checkpoint.bin" > "$tmp/old/checkpoint.bin"
refuses other_version run --resume "$tmp/old"
head -c 4000 "$tmp/run/checkpoint.bin" > "$tmp/old/checkpoint.bin"
refuses damaged run --resume "$tmp/old"
refuses missing run --resume "$tmp/none"
refuses checkpoint_every_negative run --model 3d --protocol rigid --checkpoint-every -1
refuses resume_without_dir run --resume

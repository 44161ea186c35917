#!/bin/sh
# An I/O failure during a run (here the file size limit, ulimit -f, with
# SIGXFSZ ignored so write() returns EFBIG: the same path as a full disk) is a
# run-time failure: exit status 3, one line naming the file and the reason
# (strerror), no temporary file left, and the small files still written
# (summary.json records the failure, status "I/O failure").  An --out that cannot be used at all is
# bad input, found before the run: exit 2.
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# 120 blocks of 512 bytes: the first droplet frame (~53 kB) fits, the
# second (~64 kB, with velocities) does not
sh -c 'trap "" XFSZ; ulimit -f 120; exec "$@"' sh "$bin" run --model 3d --protocol rigid --theta-eq 90 \
  --t-end 0.05 --quiet --out "$tmp/o" 2> "$tmp/err"
rc=$?
msg=$(head -n 1 "$tmp/err")
lines=$(wc -l < "$tmp/err")
case "$msg" in *"$tmp/o/drop_0001.vtu"*"File too large"*) named=1 ;; *) named=0 ;; esac
[ $rc -eq 3 ] && [ "$lines" -eq 1 ] && [ $named -eq 1 ] && ok=PASS || ok=FAIL
echo "$ok io_failure_mid_run_exits_3: exit $rc, $lines line: $msg"
left=$(ls -a "$tmp/o" | grep -c '\.tmp')
st=$(grep -o '"status": *"[^"]*"' "$tmp/o/summary.json" 2>/dev/null)
grep -q '"error": ".*File too large' "$tmp/o/summary.json" 2>/dev/null && rec=1 || rec=0
case "$st" in *'"I/O failure"') stok=1 ;; *) stok=0 ;; esac
[ "$left" -eq 0 ] && [ $rec -eq 1 ] && [ $stok -eq 1 ] && ok=PASS || ok=FAIL
echo "$ok io_failure_leaves_no_partial_file: $left temporary files, summary.json $st, failure recorded: $rec"
: > "$tmp/file"
"$bin" run --model 3d --protocol rigid --t-end 0.01 --quiet --out "$tmp/file/sub" 2> "$tmp/err2"
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l < "$tmp/err2")" -eq 1 ] && ok=PASS || ok=FAIL
echo "$ok io_unusable_out_is_bad_input: exit $rc: $(head -n 1 "$tmp/err2")"

#!/bin/sh
# Run a study's runs.txt: one line of `dropsheet run` arguments per run
# (with --out DIR), '#' comments and blank lines skipped.
#
#   scripts/sweep.sh RUNS.txt [JOBS]     all lines, JOBS at a time (default 2;
#                                        RUNS.txt - reads the lines from stdin)
#   scripts/sweep.sh --line N RUNS.txt   line N of the runs (1-based, comments
#                                        not counted): one Slurm array task
#   scripts/sweep.sh --count RUNS.txt    number of runs
#
# A run is skipped when DIR/summary.json exists and DIR/run.key holds the key
# of its inputs: sha256 of the argument line and of the binary (so a rebuilt
# code reruns everything, a changed line reruns that run).  Each run gets
# --threads $THREADS (default 1) unless its line sets --threads, and --quiet;
# neither enters the key.  DIR/run.rc holds the exit status (0 ok, 3 a
# numerical failure whose last good state is in DIR); DIR/run.log its stderr.
# A run in progress holds DIR/run.lock; other sweeps skip it.
# Environment: DROPSHEET (binary, default ./bin/dropsheet), THREADS, FORCE=1
# (rerun even if finished, and break a stale lock).
set -eu
bin=${DROPSHEET:-./bin/dropsheet}

runs_of() { grep -v '^[[:space:]]*#' "$1" | grep -v '^[[:space:]]*$' || true; }

out_of() { # the --out DIR of an argument line
  printf '%s\n' "$1" | awk '{for (i = 1; i < NF; i++) if ($i == "--out") print $(i + 1)}
                            {for (i = 1; i <= NF; i++) if ($i ~ /^--out=/) print substr($i, 7)}'
}

one() { # run one argument line unless finished with the same key
  line=$1
  dir=$(out_of "$line")
  [ -n "$dir" ] || { echo "sweep: no --out in: $line" >&2; return 2; }
  key=$( { printf '%s\n' "$line"; sha256sum < "$bin"; } | sha256sum | cut -c1-16)
  if [ -z "${FORCE:-}" ] && [ -f "$dir/summary.json" ] && [ -f "$dir/run.key" ] &&
     [ "$(cat "$dir/run.key")" = "$key" ]; then
    echo "sweep: up to date  $dir"
    return 0
  fi
  mkdir -p "$dir"
  [ -n "${FORCE:-}" ] && rmdir "$dir/run.lock" 2> /dev/null
  if ! mkdir "$dir/run.lock" 2> /dev/null; then # another sweep (or array task) runs it
    echo "sweep: running elsewhere  $dir (a stale $dir/run.lock: remove it or FORCE=1)"
    return 0
  fi
  trap 'rmdir "$dir/run.lock" 2> /dev/null' EXIT INT TERM
  rm -f "$dir/run.key" "$dir/run.rc"
  extra="--quiet"
  case " $line " in *" --threads "*|*" --threads="*) ;; *) extra="$extra --threads ${THREADS:-1}" ;; esac
  t0=$(date +%s)
  # shellcheck disable=SC2086 # the line is a list of arguments
  set +e; "$bin" run $line $extra 2> "$dir/run.log"; rc=$?; set -e
  echo "$rc" > "$dir/run.rc"
  echo "$key" > "$dir/run.key.tmp" && mv "$dir/run.key.tmp" "$dir/run.key"
  echo "sweep: exit $rc  $(( $(date +%s) - t0 )) s  $dir"
  [ "$rc" = 0 ] || [ "$rc" = 3 ] # a numerical failure is a result (drawn hollow), not a sweep error
}

case "${1:-}" in
  --one) one "$2" ;;
  --line)
    l=$(runs_of "$3" | sed -n "$2p")
    [ -n "$l" ] || { echo "sweep: no run $2 in $3" >&2; exit 2; }
    one "$l" ;;
  --count) runs_of "$2" | wc -l ;;
  ""|-h|--help) sed -n '2,19p' "$0"; exit 2 ;;
  *)
    [ "$1" = - ] || [ -f "$1" ] || { echo "sweep: no runs file $1" >&2; exit 2; }
    [ -x "$bin" ] || { echo "sweep: no binary $bin (make bin/dropsheet)" >&2; exit 2; }
    runs_of "$1" | tr '\n' '\0' | xargs -0 -n 1 -P "${2:-2}" sh "$0" --one ;;
esac

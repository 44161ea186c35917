#!/bin/sh
# Factorisation reuse (src/system.c): a solve that reuses an earlier LU is
# accepted only at backward error 1e-12, so the forward error per solve is
# below 1e-12 / rcond (rcond ~ 4e-6 here: ~3e-7), and a relaxing flow does not
# amplify it.  Two coarse runs, --factor fresh and --factor reuse, must agree
# to 1e-7 relative in the final shape and energy.  On the rigid plane the
# reusing run must really reuse (more reusing solves than fresh
# factorisations); on the sheet, whose tilting base normals change the stiff
# slip rows every step, it falls back to fresh factors (counts printed).
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
for scene in "rigid --theta-eq 60" "clamped --thickness 0.02"; do
  name=$(echo $scene | cut -d' ' -f1)
  for f in fresh reuse; do
    "$bin" run --protocol $scene --t-end 0.15 --factor $f --quiet --out "$tmp/${name}_$f" ||
      echo "FAIL factor_reuse_${name}_$f: exit status $?"
  done
  a="$tmp/${name}_fresh/summary.json"; b="$tmp/${name}_reuse/summary.json"
  [ -f "$a" ] && [ -f "$b" ] || continue
  awk -v r1=$(num contact_radius $a) -v r2=$(num contact_radius $b) -v h1=$(num h $a) -v h2=$(num h $b) \
      -v e1=$(num energy $a) -v e2=$(num energy $b) -v nf=$(num factorisations_fresh $b) \
      -v nr=$(num solves_reusing_factors $b) -v name=$name 'BEGIN {
    d = 0; x = (r2 - r1) / r1; if (x < 0) x = -x; if (x > d) d = x
    x = (h2 - h1) / h1; if (x < 0) x = -x; if (x > d) d = x
    x = (e2 - e1) / e1; if (x < 0) x = -x; if (x > d) d = x
    printf "%s factor_reuse_%s: fresh vs reuse: largest relative difference %.2e (< 1e-7) in a, h, energy; %d fresh factorisations, %d reusing solves\n",
      (d < 1e-7 && (name != "rigid" || nr > nf)) ? "PASS" : "FAIL", name, d, nf, nr }'
done

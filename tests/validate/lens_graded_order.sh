#!/bin/sh
# Neumann lens (theta_eq 90, T = 2) on the graded sheets g2, g3, g4 (h_cl
# 0.05, 0.025, 0.0125) under the droplet DROP (default fine): the observed
# order of the h_l error in h_cl must be at least 1.5 (issue 11; first
# order on the uniform sheets, where the transfer rounds the ridge over the
# sheet's spacing), on the last halving and over both.  On the coarse
# droplet the droplet's own error (~0.3 %) is as large as the sheet's from
# g2 on and the order is not a clean number (docs/model.md section 8).
# Long (three fine runs, ~15-20 min on 2 cores): make validate only.
bin=${DROPSHEET:-./bin/dropsheet}
drop=${DROP:-fine}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
errs=""
for g in g2 g3 g4; do
  "$bin" run --model 3d --protocol tension --tension 2 --theta-eq 90 --drop-mesh meshes/drop_$drop.msh \
    --sheet-mesh meshes/sheet_$g.msh --t-end 2 --quiet --out "$tmp/$g"
  rc=$?
  if [ $rc -ne 0 ]; then echo "FAIL lens_graded_order_$drop: $g exit status $rc"; exit 0; fi
  errs="$errs $(awk -v h=$(num h_l "$tmp/$g/summary.json") 'BEGIN { e = h / 0.26792 - 1; printf "%.6g", e < 0 ? -e : e }')"
done
set -- $errs
awk -v e2=$1 -v e3=$2 -v e4=$3 -v d=$drop 'BEGIN {
  p1 = log(e2 / e3) / log(2); p2 = log(e3 / e4) / log(2); p = log(e2 / e4) / log(4)
  printf "%s lens_graded_order_%s: |h_l error| g2 %.4f%% g3 %.4f%% g4 %.4f%%, observed orders %.2f, %.2f (over both %.2f; want >= 1.5)\n",
    (p2 >= 1.5 && p >= 1.5) ? "PASS" : "FAIL", d, 100 * e2, 100 * e3, 100 * e4, p1, p2, p }'

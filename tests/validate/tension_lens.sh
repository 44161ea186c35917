#!/bin/sh
# Neumann lens (issue: the elastic sheet): a droplet of V = 2 pi/3 with
# theta_eq = 90 deg on a sheet of constant tension T = 2 (protocol tension)
# relaxes to the exact lens: theta_u = 75.522, lower cap angle 28.955 deg,
# contact radius 1.03763, h_u = 0.80375, h_l = 0.26792.  Coarse meshes in
# `make test` (tolerance 4 %, angles 2 deg), fine under `make validate`
# (2 %, 1 deg).
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mesh=coarse; tol=0.04; dtol=2.0
if [ -n "${DS_VALIDATE:-}" ]; then mesh=fine; tol=0.02; dtol=1.0; fi
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
start=$(date +%s)
"$bin" run --protocol tension --tension 2 --theta-eq 90 --mesh $mesh --t-end 2 --quiet --out "$tmp/lens"
rc=$?
wall=$(( $(date +%s) - start ))
if [ $rc -ne 0 ]; then echo "FAIL tension_lens_$mesh: exit status $rc"; exit 1; fi
s="$tmp/lens/summary.json"
awk -v a=$(num contact_radius "$s") -v hu=$(num h_u "$s") -v hl=$(num h_l "$s") \
    -v tu=$(num theta_u_deg "$s") -v tl=$(num theta_l_deg "$s") -v tol=$tol -v dtol=$dtol \
    -v mesh=$mesh -v wall=$wall -v steps=$(num steps "$s") 'BEGIN {
  ae = 1.03763; hue = 0.80375; hle = 0.26792; tue = 75.522; tle = 28.955
  e1 = (a - ae) / ae; e2 = (hu - hue) / hue; e3 = (hl - hle) / hle
  ok = (e1 < tol && -e1 < tol && e2 < tol && -e2 < tol && e3 < tol && -e3 < tol)
  printf "%s tension_lens_shape_%s: a=%.5f (%+.2f%%) h_u=%.5f (%+.2f%%) h_l=%.5f (%+.2f%%) tol %.0f%%, %d steps, %d s\n",
    ok ? "PASS" : "FAIL", mesh, a, 100*e1, hu, 100*e2, hl, 100*e3, 100*tol, steps, wall
  okt = (tu - tue < dtol && tue - tu < dtol && tl - tle < dtol && tle - tl < dtol)
  printf "%s tension_lens_angles_%s: theta_u=%.3f (exact %.3f) theta_l=%.3f (exact %.3f), tol %.1f deg\n",
    okt ? "PASS" : "FAIL", mesh, tu, tue, tl, tle, dtol
}'

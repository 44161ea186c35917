#!/bin/sh
# Equilibrium at the extremes (issue: runs that survive): on the rigid plane
# a droplet started as the hemisphere (V = 2 pi/3) run with the default
# "until equilibrium" (no --t-end; cap 50 tau0) must report converged: true,
# and its cap must be the exact spherical cap of its Young angle:
#   a^3 = 2 sin^3(th) / ((1-cos th)^2 (2+cos th)),  h = a (1-cos th)/sin th.
# make test: 30 and 150 deg (the extremes); tests/validate/rigid_sweep.sh:
# 30, 45, ..., 150.  Coarse mesh; tolerance 2 % on a and h: the coarse
# error grows towards the extremes (the contact-line angle is resolved by
# one row of triangles: -0.5 % in a at 30 deg, +1.1 % at 135 deg;
# docs/model.md "Equilibrium test"), 1 % between 60 and 120 (rigid_caps.sh).
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
angles=${RIGID_ANGLES:-30 150}
tol=0.02
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
for th in $angles; do
  out="$tmp/r$th"
  start=$(date +%s)
  "$bin" run --protocol rigid --theta-eq $th --mesh coarse --quiet --out "$out"
  rc=$?
  wall=$(( $(date +%s) - start ))
  if [ $rc -ne 0 ]; then echo "FAIL rigid_equilibrium_$th: exit status $rc"; continue; fi
  s="$out/summary.json"
  conv=$(grep -o '"converged": *[a-z]*' "$s" | sed 's/.*: *//')
  awk -v th=$th -v a=$(num contact_radius "$s") -v h=$(num h_u "$s") -v tm=$(num theta_micro_deg "$s") \
      -v dv=$(num volume_rel_error "$s") -v tf=$(num t_final "$s") -v steps=$(num steps "$s") \
      -v conv="$conv" -v tol=$tol -v wall=$wall 'BEGIN {
    pi = atan2(0, -1); t = th * pi / 180
    ae = (2 * sin(t)^3 / ((1 - cos(t))^2 * (2 + cos(t))))^(1/3); he = ae * (1 - cos(t)) / sin(t)
    ea = (a - ae) / ae; eh = (h - he) / he
    ok = conv == "true" && ea < tol && -ea < tol && eh < tol && -eh < tol && dv < 1e-6 && -dv < 1e-6
    printf "%s rigid_equilibrium_%s: converged %s at t=%.3f (%d steps, %d s); a=%.5f (exact %.5f, %+.2f%%) h=%.5f (exact %.5f, %+.2f%%) theta_micro %.2f, volume %.1e; tol %.0f%%\n",
      ok ? "PASS" : "FAIL", th, conv, tf, steps, wall, a, ae, 100 * ea, h, he, 100 * eh, tm, dv, 100 * tol
  }'
done

#!/bin/sh
# Equilibrium at the extremes (issue: runs that survive): on the rigid plane
# a droplet started as the hemisphere (V = 2 pi/3) run with the default
# "until equilibrium" (no --t-end; cap 50 tau0) must report converged: true,
# and its cap must be the exact spherical cap of its Young angle:
#   a^3 = 2 sin^3(th) / ((1-cos th)^2 (2+cos th)),  h = a (1-cos th)/sin th.
# make test: 30, 45, ..., 150 deg (36 s); RIGID_MESH=fine for the fine mesh
# (tests/validate/rigid_sweep.sh).  (The 150 deg cap failed here for a
# while: its smooth volume drifted +2.5 % and the height fit picked up
# vertices of the overhang; docs/model.md "Exact volume".)  Required: converged, the volume, the
# contact angle theta_micro within 2 deg of theta_eq (the contact line is
# resolved by one row of triangles; the tolerance of rigid_caps.sh), and a
# and h within the exact caps of theta_eq -/+ 2 deg, i.e. the shape is the
# exact cap to the angular resolution of the coarse mesh.  That band widens
# towards the extremes because a(theta) and h(theta) get steep: at 150 deg
# a -1 deg angle error is +3 % in a (measured: theta_micro 148.95, a +2.2 %,
# h +0.05 %); at 90 deg it is +-1.7 % (the 1 % of rigid_caps.sh holds there).
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
angles=${RIGID_ANGLES:-30 45 60 75 90 105 120 135 150}
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
for th in $angles; do
  out="$tmp/r$th"
  start=$(date +%s)
  "$bin" run --model 3d --protocol rigid --theta-eq $th --mesh ${RIGID_MESH:-coarse} --quiet --out "$out"
  rc=$?
  wall=$(( $(date +%s) - start ))
  if [ $rc -ne 0 ]; then echo "FAIL rigid_equilibrium_$th: exit status $rc"; continue; fi
  s="$out/summary.json"
  conv=$(grep -o '"converged": *[a-z]*' "$s" | sed 's/.*: *//')
  awk -v th=$th -v a=$(num contact_radius "$s") -v h=$(num h_u "$s") -v tm=$(num theta_micro_deg "$s") \
      -v dv=$(num volume_rel_error "$s") -v tf=$(num t_final "$s") -v steps=$(num steps "$s") \
      -v conv="$conv" -v wall=$wall '
  function cap_a(t) { return (2 * sin(t)^3 / ((1 - cos(t))^2 * (2 + cos(t))))^(1/3) }
  function cap_h(t) { return cap_a(t) * (1 - cos(t)) / sin(t) }
  BEGIN {
    pi = atan2(0, -1); t = th * pi / 180; d = 2 * pi / 180
    ae = cap_a(t); he = cap_h(t)
    ea = (a - ae) / ae; eh = (h - he) / he
    # a falls and h rises with theta
    ina = a <= cap_a(t - d) && a >= cap_a(t + d); inh = h >= cap_h(t - d) && h <= cap_h(t + d)
    ok = conv == "true" && tm - th < 2 && th - tm < 2 && ina && inh && dv < 1e-6 && -dv < 1e-6
    printf "%s rigid_equilibrium_%s: converged %s at t=%.3f (%d steps, %d s); theta_micro %.2f (tol 2 deg); a=%.5f (exact %.5f, %+.2f%%; band %+.1f..%+.1f%%) h=%.5f (exact %.5f, %+.2f%%; band %+.1f..%+.1f%%); volume %.1e\n",
      ok ? "PASS" : "FAIL", th, conv, tf, steps, wall, tm, a, ae, 100 * ea, 100 * (cap_a(t + d) / ae - 1),
      100 * (cap_a(t - d) / ae - 1), h, he, 100 * eh, 100 * (cap_h(t - d) / he - 1), 100 * (cap_h(t + d) / he - 1), dv
  }'
done

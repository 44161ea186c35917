#!/bin/sh
# A droplet on a rigid plane relaxes from the hemisphere (V = 2 pi/3) to the
# spherical cap of its Young angle (issue: droplet on a rigid substrate).
# Exact caps of volume 2 pi/3: a^3 = 2 sin^3(th) / ((1-cos th)^2 (2+cos th)),
# h = a (1 - cos th)/sin th.  Tolerance 1 % on the coarse mesh (0.3 % on the
# fine mesh under `make validate`).
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mesh=coarse; tol=0.01; dtol=2.0
if [ -n "${DS_VALIDATE:-}" ]; then mesh=fine; tol=0.003; dtol=1.0; fi
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
for th in 60 90 120; do
  out="$tmp/r$th"
  start=$(date +%s)
  "$bin" run --model 3d --protocol rigid --theta-eq $th --mesh $mesh --t-end 4 --quiet --out "$out"
  rc=$?
  wall=$(( $(date +%s) - start ))
  if [ $rc -ne 0 ]; then echo "FAIL rigid_cap_$th: exit status $rc"; continue; fi
  s="$out/summary.json"
  a=$(num contact_radius "$s"); h=$(num h_u "$s"); tm=$(num theta_micro_deg "$s")
  tM=$(num theta_macro_deg "$s"); dv=$(num volume_rel_error "$s"); conv=$(grep -o '"converged": *[a-z]*' "$s")
  de=$(num max_energy_increase "$s"); der=$(num max_energy_increase_remesh "$s"); en=$(num energy "$s"); ma=$(num min_angle_deg "$s"); steps=$(num steps "$s")
  awk -v th=$th -v a=$a -v h=$h -v tm=$tm -v tM=$tM -v dv=$dv -v tol=$tol -v dtol=$dtol \
      -v mesh=$mesh -v conv="$conv" -v de=$de -v der=$der -v en=$en -v ma=$ma -v steps=$steps -v wall=$wall 'BEGIN {
    pi = atan2(0, -1); t = th * pi / 180
    ae = (2 * sin(t)^3 / ((1 - cos(t))^2 * (2 + cos(t))))^(1/3); he = ae * (1 - cos(t)) / sin(t)
    ea = (a - ae) / ae; eh = (h - he) / he
    ok = (ea < tol && ea > -tol && eh < tol && eh > -tol)
    printf "%s rigid_cap_%s_%s: a=%.6f (exact %.6f, %+.3f%%) h=%.6f (exact %.6f, %+.3f%%) %s steps=%d wall=%ds\n",
      ok ? "PASS" : "FAIL", th, mesh, a, ae, 100*ea, h, he, 100*eh, conv, steps, wall
    okt = (tm - th < dtol && th - tm < dtol && tM - th < dtol && th - tM < dtol)
    printf "%s rigid_angles_%s_%s: theta_micro=%.3f theta_macro=%.3f (Young %s, tol %.1f deg)\n",
      okt ? "PASS" : "FAIL", th, mesh, tm, tM, th, dtol
    okv = (dv < 1e-6 && dv > -1e-6)
    printf "%s rigid_volume_%s_%s: relative volume error %.3g (< 1e-6)\n", okv ? "PASS" : "FAIL", th, mesh, dv
    # dynamics steps descend (semi-implicit step); redistribution steps may
    # raise the discrete area by O(h^2) of the motion: bounded relative 1e-5
    printf "%s rigid_energy_descent_%s_%s: largest increase %.3g in a dynamics step, %.3g (rel %.1e) in a redistribution step, min angle %.1f deg\n",
      (de <= 1e-12 * en && der < 1e-5 * en) ? "PASS" : "FAIL", th, mesh, de, der, der / en, ma
  }'
done

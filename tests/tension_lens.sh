#!/bin/sh
# Neumann lens (issue: the elastic sheet): a droplet of V = 2 pi/3 with
# theta_eq = 90 deg on a sheet of constant tension T = 2 (protocol tension)
# relaxes to the exact lens: theta_u = 75.522, lower cap angle 28.955 deg,
# contact radius 1.03763, h_u = 0.80375, h_l = 0.26792, and the sheet
# outside flat at the height of its clamped edges, so the contact line at
# z = 0, the droplet's top at 0.80375 and its bottom at -0.26792.
# make test, the issue's 1 % / 0.5 deg (issue 11) on the coarse droplet:
#  - ring_coarse: the default of the tension protocol, the sheet's ring of
#    edges on the contact line (--contact-transfer ring, sheet_r2; measured
#    December 20: h_l -0.29 %, h_u +0.30 %, a +0.01 %, theta_l -0.17,
#    theta_u +0.12 deg; docs/model.md section 8, "A sheet that carries the
#    kink");
#  - smooth_coarse: the smooth transfer of the Skalak protocols on
#    sheet_g2i, which the lens is the one exact check of (h_l +0.18 %, h_u
#    +0.22 %, a -0.01 %, theta_u +0.13, theta_l -0.00 deg with the quadratic
#    basis under the base; "The quadratic basis under the base").
# make validate (DS_VALIDATE): the fine droplet
#  - ring_fine (sheet_r2f) at the issue's 0.3 % / 0.2 deg, and its errors
#    must shrink from ring_coarse (tension_lens_ring_converges: h_l, h_u,
#    theta_l, theta_u; a is within 2e-4 on both and printed), so must the
#    droplet's absolute geometry (contact line, top, bottom);
#  - smooth_fine (sheet_g2i) at the same 0.3 % / 0.2 deg, its passing the
#    saddle of t = 0.51 (the held equilibrium test) and the convergence of
#    a, h_l, theta_l and the droplet's absolute geometry from
#    smooth_coarse.  These FAIL, known (they did before the ring became the
#    lens's default; December 20: h_l -0.92 %, theta_u +0.63 deg, t_final
#    0.736, errors growing from coarse to fine): the smooth transfer's
#    coarse agreement is a cancellation of three errors (section 8, "What
#    the lens's remaining error is made of").  Kept as failing checks, not
#    loosened: they are what the smooth transfer of the Skalak protocols
#    still owes.
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
lens() { # name mesh tol dtol [args] -> prints checks, writes $tmp/err_<name>
  name=$1; mesh=$2; tol=$3; dtol=$4; shift 4
  start=$(date +%s)
  "$bin" run --model 3d --protocol tension --tension 2 --theta-eq 90 --mesh $mesh "$@" --t-end 2 --quiet --out "$tmp/$name"
  rc=$?
  wall=$(( $(date +%s) - start ))
  if [ $rc -ne 0 ]; then echo "FAIL tension_lens_$name: exit status $rc"; return; fi
  s="$tmp/$name/summary.json"
  awk -v a=$(num contact_radius "$s") -v hu=$(num h_u "$s") -v hl=$(num h_l "$s") -v zc=$(num contact_line_z "$s") \
      -v tu=$(num theta_u_deg "$s") -v tl=$(num theta_l_deg "$s") -v tol=$tol -v dtol=$dtol \
      -v mesh=$name -v wall=$wall -v steps=$(num steps "$s") -v ef="$tmp/err_$name" 'BEGIN {
    ae = 1.03763; hue = 0.80375; hle = 0.26792; tue = 75.522; tle = 28.955
    e1 = (a - ae) / ae; e2 = (hu - hue) / hue; e3 = (hl - hle) / hle
    ok = (e1 < tol && -e1 < tol && e2 < tol && -e2 < tol && e3 < tol && -e3 < tol)
    pass = ok ? "PASS" : "FAIL"
    printf "%s tension_lens_shape_%s: a=%.5f (%+.2f%%) h_u=%.5f (%+.2f%%) h_l=%.5f (%+.2f%%) tol %.1f%%, %d steps, %d s\n",
      pass, mesh, a, 100*e1, hu, 100*e2, hl, 100*e3, 100*tol, steps, wall
    okt = (tu - tue < dtol && tue - tu < dtol && tl - tle < dtol && tle - tl < dtol)
    printf "%s tension_lens_angles_%s: theta_u=%.3f (exact %.3f) theta_l=%.3f (exact %.3f), tol %.2f deg\n",
      okt ? "PASS" : "FAIL", mesh, tu, tue, tl, tle, dtol
    a1 = e1 < 0 ? -e1 : e1; a3 = e3 < 0 ? -e3 : e3; du = tu - tue; dl = tl - tle
    a2 = e2 < 0 ? -e2 : e2
    # absolute geometry: contact line, top, bottom (exact 0, h_u, -h_l)
    zt = zc + hu - hue; zb = zc - hl + hle
    printf "INFO tension_lens_geometry_%s: contact line z %+.5f, top %+.5f, bottom %+.5f against the exact lens\n", mesh, zc, zt, zb
    printf "%g %g %g %g %g %g %g %g\n", a1, a3, du < 0 ? -du : du, dl < 0 ? -dl : dl, a2,
      zc < 0 ? -zc : zc, zt < 0 ? -zt : zt, zb < 0 ? -zb : zb > ef
  }'
}
lens ring_coarse coarse 0.01 0.5
lens smooth_coarse coarse 0.01 0.5 --contact-transfer smooth
# converges NAME COARSE FINE ANGLES_TOO: the errors of COARSE shrink in FINE
converges() {
  [ -f "$tmp/err_$2" ] && [ -f "$tmp/err_$3" ] || { echo "FAIL tension_lens_$1_converges: a run failed"; return; }
  read c1 c3 cu cl c2 cz ct cb < "$tmp/err_$2"; read f1 f3 fu fl f2 fz ft fb < "$tmp/err_$3"
  awk -v n=$1 -v all=$4 -v c1=$c1 -v c3=$c3 -v cu=$cu -v cl=$cl -v c2=$c2 -v f1=$f1 -v f3=$f3 -v fu=$fu -v fl=$fl -v f2=$f2 'BEGIN {
    if (all) {
      ok = f3 < c3 && f2 < c2 && fl < cl && fu < cu && f1 < 2e-4 && c1 < 2e-4
      printf "%s tension_lens_%s_converges: |err| coarse -> fine: h_l %.4f -> %.4f, h_u %.4f -> %.4f, theta_l %.3f -> %.3f, theta_u %.3f -> %.3f (a %.5f -> %.5f, both within 2e-4)\n",
        ok ? "PASS" : "FAIL", n, c3, f3, c2, f2, cl, fl, cu, fu, c1, f1
    } else
      printf "%s tension_lens_%s_converges: |err| coarse -> fine: a %.4f -> %.4f, h_l %.4f -> %.4f, theta_l %.3f -> %.3f (not required: h_u %.4f -> %.4f, theta_u %.3f -> %.3f)\n",
        (f1 < c1 && f3 < c3 && fl < cl) ? "PASS" : "FAIL", n, c1, f1, c3, f3, cl, fl, c2, f2, cu, fu }'
  awk -v n=$1 -v cz=$cz -v ct=$ct -v cb=$cb -v fz=$fz -v ft=$ft -v fb=$fb 'BEGIN {
    printf "%s tension_lens_%s_geometry_converges: |err| coarse -> fine: contact line z %.5f -> %.5f, top %.5f -> %.5f, bottom %.5f -> %.5f\n",
      (fz < cz && ft < ct && fb < cb) ? "PASS" : "FAIL", n, cz, fz, ct, ft, cb, fb }'
}
if [ -n "${DS_VALIDATE:-}" ]; then
  lens ring_fine fine 0.003 0.2
  converges ring ring_coarse ring_fine 1
  lens smooth_fine fine 0.003 0.2 --contact-transfer smooth
  # the held equilibrium test (docs/model.md section 7, "Why the hold"):
  # without it the smooth fine lens stopped at t = 0.51 next to a saddle,
  # before a contact-line event at t ~ 0.7 took it to its resting state (t = 1.15)
  tf=$(num t_final "$tmp/smooth_fine/summary.json")
  awk -v tf="$tf" 'BEGIN { printf "%s tension_lens_smooth_fine_past_saddle: t_final %.3f (the saddle passed at 0.51, the event at ~0.7; want >= 0.8)\n", (tf >= 0.8) ? "PASS" : "FAIL", tf }'
  converges smooth smooth_coarse smooth_fine 0
fi

#!/bin/sh
# The paper's statements on the elastic-sheet scenes (issue: the elastic
# sheet), coarse meshes, t_end 0.6: thicker sheets lift the droplet (h_l
# falls, h_u rises, h changes little), theta_macro > theta_eq, theta_micro
# ~ theta_eq; isotropic stretch e = 0.05 lifts it further.  Uniaxial e = 0.15
# (issue 10), settled (t_end 3: the mean contact angle changes < 0.1 deg over
# the last tau0, results/uniaxial/): clamped lateral edges elongate the
# footprint least (aspect < 1.06), controlled ones more, free ones (sliding
# grips) most, each step by more than the pinning tolerance delta = |aspect
# - 1| of the unstretched clamped scene, which is round by symmetry, so its
# aspect ratio measures how much the sheet mesh pins the contact line.
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
run() { # name args...
  n=$1; shift
  "$bin" run "$@" --mesh coarse --sheet-mesh meshes/sheet_coarse.msh --t-end ${T:-0.6} --quiet --out "$tmp/$n" || echo "FAIL sheet_scene_$n: exit status $?"
}
# (the uniform sheets, not the graded defaults: these are the paper's
# trends, and the graded sheets' Skalak step would make this 7 runs of
# minutes each; the graded sheets' accuracy is make convergence's)
run thin --protocol clamped --thickness 0.01 --theta-eq 90
run thick --protocol clamped --thickness 0.045 --theta-eq 90
run mid --protocol clamped --thickness 0.02 --theta-eq 90
run iso --protocol isotropic --thickness 0.02 --theta-eq 90 --strain 0.05
T=2 run round --protocol clamped --thickness 0.02 --theta-eq 90 # reaches equilibrium, t ~ 1
T=3 run uni --protocol uniaxial --lateral clamped --thickness 0.02 --theta-eq 90 --strain 0.15
T=3 run unic --protocol uniaxial --lateral controlled --thickness 0.02 --theta-eq 90 --strain 0.15
T=3 run unif --protocol uniaxial --lateral free --grips sliding --thickness 0.02 --theta-eq 90 --strain 0.15
for n in thin thick mid iso round uni unic unif; do
  s="$tmp/$n/summary.json"
  [ -f "$s" ] || continue
  eval "hl_$n=$(num h_l $s) hu_$n=$(num h_u $s) h_$n=$(num h $s) tM_$n=$(num theta_macro_deg $s) tm_$n=$(num theta_micro_deg $s) ar_$n=$(num aspect_ratio $s) dv_$n=$(num volume_rel_error $s)"
done
awk -v hl1=$hl_thin -v hl2=$hl_thick -v hu1=$hu_thin -v hu2=$hu_thick -v h1=$h_thin -v h2=$h_thick \
    -v tM1=$tM_thin -v tM2=$tM_thick -v tm1=$tm_thin -v tm2=$tm_thick -v hlm=$hl_mid -v hli=$hl_iso \
    -v aru=$ar_uni -v arc=$ar_unic -v arf=$ar_unif -v ar0=$ar_round -v dv1=$dv_thin -v dv2=$dv_thick 'BEGIN {
  printf "%s clamped_thicker_sheet_lifts_droplet: d=0.01: h_l=%.4f h_u=%.4f h=%.4f; d=0.045: h_l=%.4f h_u=%.4f h=%.4f\n",
    (hl2 < hl1 && hu2 > hu1) ? "PASS" : "FAIL", hl1, hu1, h1, hl2, hu2, h2
  printf "%s clamped_total_height_changes_little: h %.4f -> %.4f (%.1f%%, < 10%%)\n",
    ((h2 - h1) / h1 < 0.1 && (h1 - h2) / h1 < 0.1) ? "PASS" : "FAIL", h1, h2, 100 * (h2 - h1) / h1
  printf "%s clamped_macro_angle_above_young: theta_macro %.2f (d=0.01), %.2f (d=0.045) > 90\n",
    (tM1 > 90 && tM2 > 90) ? "PASS" : "FAIL", tM1, tM2
  # against the sheet surface at the line; the coarse sheet resolves the
  # ridge under the line over ~2 edges, which costs a few degrees, first
  # order in h (86.5 coarse, 88.0 fine at d = 0.02; docs/model.md)
  printf "%s clamped_micro_angle_near_young: theta_micro %.2f, %.2f (within 6 deg of 90)\n",
    (tm1 - 90 < 6 && 90 - tm1 < 6 && tm2 - 90 < 6 && 90 - tm2 < 6) ? "PASS" : "FAIL", tm1, tm2
  printf "%s isotropic_stretch_lifts_droplet: h_l %.4f (clamped d=0.02) -> %.4f (e=0.05)\n",
    (hli < 0.7 * hlm) ? "PASS" : "FAIL", hlm, hli
  delta = ar0 > 1 ? ar0 - 1 : 1 - ar0
  printf "%s uniaxial_clamped_lateral_least_elongated: aspect %.4f (clamped lateral, < 1.06), controlled %.4f more by > delta %.4f\n",
    (aru < 1.06 && arc - aru > delta) ? "PASS" : "FAIL", aru, arc, delta
  printf "%s uniaxial_free_lateral_elongates_most: aspect %.4f (free, sliding grips) > %.4f (controlled) by > delta %.4f\n",
    (arf - arc > delta) ? "PASS" : "FAIL", arf, arc, delta
  printf "%s sheet_scenes_conserve_volume: relative volume error %.2e, %.2e (< 1e-6)\n",
    (dv1 < 1e-6 && -dv1 < 1e-6 && dv2 < 1e-6 && -dv2 < 1e-6) ? "PASS" : "FAIL", dv1, dv2
}'
# Start-up on the fine meshes with free lateral edges (docs/model.md section
# 8, the load ramp): the slack sheet answers the droplet's first load at
# once; applied in one step it lifted the contact line past the cap's first
# row of vertices and the run stopped with exit 3 at its second step.  Four
# steps (~20 s) must run and keep the droplet's triangles sound: at the old
# automatic step 0.002 (the adaptive step covers t = 0.008 in two).
"$bin" run --protocol uniaxial --lateral free --thickness 0.02 --theta-eq 90 --strain 0.15 \
  --mesh fine --sheet-mesh meshes/sheet_fine.msh --t-end 0.008 --dt 0.002 --quiet --out "$tmp/fine_free" 2> "$tmp/fine_free.err"
rc=$?
ma=$(num min_angle_deg "$tmp/fine_free/summary.json" 2>/dev/null)
st=$(num steps "$tmp/fine_free/summary.json" 2>/dev/null)
awk -v rc=$rc -v ma="${ma:-0}" -v st="${st:-0}" -v why="$(head -1 "$tmp/fine_free.err")" 'BEGIN {
  printf "%s sheet_startup_fine_free_edges: exit %d after %d steps, smallest droplet angle %.1f deg (> 10) %s\n",
    (rc == 0 && st >= 3 && ma > 10) ? "PASS" : "FAIL", rc, st, ma, why }'

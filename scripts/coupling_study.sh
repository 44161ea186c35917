#!/bin/sh
# The droplet-sheet transfer radius (docs/model.md section 8), make
# coupling-study: for rho in {0 (barycentric), 1, 1.25, 1.5, 2} sheet edges,
# the coarse Neumann lens (protocol tension, T = 2, theta_eq = 90; errors
# against the exact lens) and the coarse clamped scene (d = 0.02, theta_eq =
# 90): largest shape speed over the last quarter of the run (a chattering
# contact line shows here), its footprint aspect ratio (1 by symmetry: the
# departure is the contact line pinned by the sheet's mesh), steps, wall
# time -> results/coupling/table.csv.  REUSE=1 re-reads existing runs.
set -u
bin=${DROPSHEET:-./bin/dropsheet}
out=results/coupling
mkdir -p "$out"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
# largest max_normal_speed (column 8) over t > 3/4 t_final of a series.csv
late_speed() { awk -F, 'NR > 1 { t[NR] = $1; v[NR] = $8; n = NR } END {
  m = 0; for (i = 2; i <= n; i++) if (t[i] > 0.75 * t[n] && v[i] > m) m = v[i]; printf "%.4g", m }' "$1"; }
echo "rho,scene,exit,converged,steps,t_final,late_shape_speed,h_l,h_u,theta_l,theta_u,contact_radius,err_h_l,err_h_u,err_theta_l_deg,err_theta_u_deg,err_a,wall_s,aspect_ratio" > "$out/table.csv.tmp"
for rho in 0 1 1.25 1.5 2; do
  for scene in lens clamped; do
    d="$out/${scene}_rho$rho"
    if [ $scene = lens ]; then args="--protocol tension --tension 2"; else args="--protocol clamped --thickness 0.02"; fi
    if [ -n "${REUSE:-}" ] && [ -f "$d/summary.json" ]; then rc=0; else
    "$bin" run $args --theta-eq 90 --mesh coarse --t-end 1.5 --coupling-radius $rho \
      --threads ${THREADS:-2} --quiet --out "$d"
    rc=$?; fi
    s="$d/summary.json"
    c=$(grep -o '"converged": *[a-z]*' "$s" | sed 's/.*: *//')
    hl=$(num h_l $s); hu=$(num h_u $s); tl=$(num theta_l_deg $s); tu=$(num theta_u_deg $s); a=$(num contact_radius $s)
    errs=$(awk -v hl=$hl -v hu=$hu -v tl=$tl -v tu=$tu -v a=$a -v sc=$scene 'BEGIN {
      if (sc != "lens") { print ",,,,"; exit }
      printf "%.4f,%.4f,%.3f,%.3f,%.4f", hl / 0.26792 - 1, hu / 0.80375 - 1, tl - 28.955, tu - 75.522, a / 1.03763 - 1 }')
    echo "$rho,$scene,$rc,$c,$(num steps $s),$(num t_final $s),$(late_speed $d/series.csv),$hl,$hu,$tl,$tu,$a,$errs,$(num wall_s $s),$(num aspect_ratio $s)" >> "$out/table.csv.tmp"
    tail -1 "$out/table.csv.tmp"
  done
done
mv "$out/table.csv.tmp" "$out/table.csv"

#!/bin/sh
# The droplet-sheet transfer radius (docs/model.md section 8), make
# coupling-study: for rho in {0 (barycentric), 1, 1.25, 1.5, 2} sheet edges
# on a disc (--coupling-line 0), and the contact-line ellipse (rho across,
# line along the line: 1.25 x {2, 2.5 (default), 3} and 1.1 x 2.5),
# the coarse Neumann lens (protocol tension, T = 2, theta_eq = 90; errors
# against the exact lens), the coarse clamped scene (d = 0.02, theta_eq =
# 90) and the thinnest clamped one ("thin": d = 0.01, theta_eq = 60; FINE=1
# adds the fine lens for rho 1.25 and the ellipses): largest shape speed
# over the last quarter of the run (a chattering contact line shows here),
# its footprint aspect ratio (1 by symmetry: the departure is the contact
# line pinned by the sheet's mesh), steps, wall time -> results/coupling/table.csv.  REUSE=1 re-reads existing runs.
set -u
bin=${DROPSHEET:-./bin/dropsheet}
out=results/coupling
mkdir -p "$out"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
# largest max_normal_speed (column 8) over t > 3/4 t_final of a series.csv
late_speed() { awk -F, 'NR > 1 { t[NR] = $1; v[NR] = $8; n = NR } END {
  m = 0; for (i = 2; i <= n; i++) if (t[i] > 0.75 * t[n] && v[i] > m) m = v[i]; printf "%.4g", m }' "$1"; }
echo "rho,scene,exit,converged,steps,t_final,late_shape_speed,h_l,h_u,theta_l,theta_u,contact_radius,err_h_l,err_h_u,err_theta_l_deg,err_theta_u_deg,err_a,wall_s,aspect_ratio,line" > "$out/table.csv.tmp"
for cfg in 0:0 1:0 1.25:0 1.5:0 2:0 1.25:2 1.25:2.5 1.25:3 1.1:2.5; do
  rho=${cfg%:*}; line=${cfg#*:}
  scenes="lens clamped thin"
  [ -n "${FINE:-}" ] && [ "$rho" = 1.25 -o "$line" = 2.5 ] && scenes="$scenes lens_fine"
  for scene in $scenes; do
    d="$out/${scene}_rho$rho"
    [ "$line" = 0 ] || d="${d}_line$line"
    mesh=coarse; tend=1.5
    case $scene in
      # the smooth transfer is what this study varies (the lens's default is the ring)
      lens) args="--model 3d --protocol tension --tension 2 --theta-eq 90 --contact-transfer smooth" ;;
      lens_fine) args="--model 3d --protocol tension --tension 2 --theta-eq 90 --contact-transfer smooth"; mesh=fine; tend=2 ;;
      clamped) args="--protocol clamped --thickness 0.02 --theta-eq 90" ;;
      thin) args="--protocol clamped --thickness 0.01 --theta-eq 60"; tend=2 ;;
    esac
    if [ -n "${REUSE:-}" ] && [ -f "$d/summary.json" ]; then rc=0; else
    "$bin" run $args --mesh $mesh --t-end $tend --coupling-radius $rho --coupling-line $line \
      --threads ${THREADS:-2} --quiet --out "$d"
    rc=$?; fi
    s="$d/summary.json"
    c=$(grep -o '"converged": *[a-z]*' "$s" | sed 's/.*: *//')
    hl=$(num h_l $s); hu=$(num h_u $s); tl=$(num theta_l_deg $s); tu=$(num theta_u_deg $s); a=$(num contact_radius $s)
    errs=$(awk -v hl=$hl -v hu=$hu -v tl=$tl -v tu=$tu -v a=$a -v sc=$scene 'BEGIN {
      if (sc !~ /^lens/) { print ",,,,"; exit }
      printf "%.4f,%.4f,%.3f,%.3f,%.4f", hl / 0.26792 - 1, hu / 0.80375 - 1, tl - 28.955, tu - 75.522, a / 1.03763 - 1 }')
    echo "$rho,$scene,$rc,$c,$(num steps $s),$(num t_final $s),$(late_speed $d/series.csv),$hl,$hu,$tl,$tu,$a,$errs,$(num wall_s $s),$(num aspect_ratio $s),$line" >> "$out/table.csv.tmp"
    tail -1 "$out/table.csv.tmp"
  done
done
mv "$out/table.csv.tmp" "$out/table.csv"

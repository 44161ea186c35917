#!/bin/sh
# Uniaxial stretch e = 0.15 (paper Fig. uniaxial), make uniaxial-study:
# d = 0.02, theta_eq = 90, coarse meshes, lateral edges clamped / controlled
# / free -> results/uniaxial/table.csv (aspect ratio dx/dy, angle
# anisotropy, heights) and the run directories results/uniaxial/<lateral>.
# FINE=1 adds the fine meshes (the paper's uniaxial runs are on them; the
# sheet's mesh pins the footprint half as much), results/uniaxial/fine_<lateral>.
set -u
bin=${DROPSHEET:-./bin/dropsheet}
out=results/uniaxial
mkdir -p "$out"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
echo "lateral,exit,steps,t_final,aspect_ratio,dtheta_rel,h_l,h_u,theta_l,theta_u,theta_micro,contact_radius,volume_rel_error,wall_s,mesh" > "$out/table.csv.tmp"
meshes=coarse; [ -n "${FINE:-}" ] && meshes="coarse fine"
for mesh in $meshes; do
  for lat in clamped controlled free; do
    d="$out/$lat"; [ $mesh = fine ] && d="$out/fine_$lat"
    [ -n "${REUSE:-}" ] && [ -f "$d/summary.json" ] || \
    "$bin" run --protocol uniaxial --lateral $lat --strain 0.15 --thickness 0.02 --theta-eq 90 \
      --mesh $mesh --t-end 0.8 --threads ${THREADS:-2} --quiet --out "$d"
    rc=$?; s="$d/summary.json"
    echo "$lat,$rc,$(num steps $s),$(num t_final $s),$(num aspect_ratio $s),$(num dtheta_rel $s),$(num h_l $s),$(num h_u $s),$(num theta_l_deg $s),$(num theta_u_deg $s),$(num theta_micro_deg $s),$(num contact_radius $s),$(num volume_rel_error $s),$(num wall_s $s),$mesh" >> "$out/table.csv.tmp"
    tail -1 "$out/table.csv.tmp"
  done
done
mv "$out/table.csv.tmp" "$out/table.csv"

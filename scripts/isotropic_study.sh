#!/bin/sh
# Isotropic stretch (paper Figs. tension and focal), make isotropic-study:
# d = 0.02, theta_eq = 90, coarse meshes, e in {0, 0.01, 0.02, 0.03, 0.05, 0.1}
# -> results/isotropic/table.csv (e, h_l, h_u, h, theta_l, theta_u, focal length)
#    and results/isotropic/e<E>/stress_profile.csv (T_rr, T_phiphi vs r).
set -u
bin=${DROPSHEET:-./bin/dropsheet}
out=results/isotropic
mkdir -p "$out"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
echo "strain,exit,h_l,h_u,h,theta_l,theta_u,theta_micro,contact_radius,focal_length,volume_rel_error" > "$out/table.csv.tmp"
for e in 0 0.01 0.02 0.03 0.05 0.1; do
  d="$out/e$e"
  proto=isotropic; [ $e = 0 ] && proto=clamped
  "$bin" run --protocol $proto --strain $e --thickness 0.02 --theta-eq 90 --mesh coarse --t-end 0.8 \
    --threads ${THREADS:-2} --quiet --out "$d"
  rc=$?; s="$d/summary.json"
  echo "$e,$rc,$(num h_l $s),$(num h_u $s),$(num h $s),$(num theta_l_deg $s),$(num theta_u_deg $s),$(num theta_micro_deg $s),$(num contact_radius $s),$(num focal_length $s),$(num volume_rel_error $s)" >> "$out/table.csv.tmp"
  tail -1 "$out/table.csv.tmp"
done
mv "$out/table.csv.tmp" "$out/table.csv"

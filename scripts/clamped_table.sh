#!/bin/sh
# The clamped-sheet table of the issue (paper Fig. clamped_metrics): coarse
# meshes, d in {0.01, 0.02, 0.045} x theta_eq in {60, 90, 120} ->
# results/clamped/table.csv (one row per run) and the run directories.
# Usage: scripts/clamped_table.sh [mesh]   (make clamped-table)
set -u
bin=${DROPSHEET:-./bin/dropsheet}
mesh=${1:-coarse}
out=results/clamped
mkdir -p "$out"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
table="$out/table_$mesh.csv"
echo "d,theta_eq,exit,converged,steps,t_final,h_l,h_u,h,theta_l,theta_u,theta_macro,theta_micro,contact_radius,volume_rel_error,wall_s" > "$table.tmp"
for d in 0.01 0.02 0.045; do
  for th in 60 90 120; do
    dir="$out/${mesh}_d${d}_th${th}"
    "$bin" run --protocol clamped --thickness $d --theta-eq $th --mesh $mesh --t-end 5 \
      --threads ${THREADS:-2} --quiet --out "$dir"
    rc=$?
    s="$dir/summary.json"
    c=$(grep -o '"converged": *[a-z]*' "$s" | sed 's/.*: *//')
    echo "$d,$th,$rc,$c,$(num steps $s),$(num t_final $s),$(num h_l $s),$(num h_u $s),$(num h $s),$(num theta_l_deg $s),$(num theta_u_deg $s),$(num theta_macro_deg $s),$(num theta_micro_deg $s),$(num contact_radius $s),$(num volume_rel_error $s),$(num wall_s $s)" >> "$table.tmp"
    tail -1 "$table.tmp"
  done
done
mv "$table.tmp" "$table"

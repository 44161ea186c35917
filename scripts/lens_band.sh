#!/bin/sh
# The Neumann lens from both sides (make lens-band; docs/model.md section 8,
# "A band of resting states").  Every run of make convergence starts from
# the hemisphere (a = 1), so its contact line advances to the lens's
# a = 1.0376.  Here each configuration also starts from the same droplet
# mesh stretched to a = 1.07 (x, y times 1.07, z divided by 1.07^2, the
# volume kept), so that the line recedes to the lens.  Where the two
# resting states differ, the discrete lens has a band of pinned equilibria,
# and its width bounds what one run can claim.
#   CONFIGS  "drop:sheet:across ..." (across 0: the default width, the
#            --coupling-radius; sheets r*: --contact-transfer ring, across
#            unused; default below; the configurations on g2, g3
#            and g4 with the linear basis are in results/convergence/linear/)
#   THREADS  per run (2)
# energy: of droplet and sheet together (summary.json "energy").
# -> results/convergence/band.csv (one row per run, replacing an earlier row
# of the same configuration and start; shapes not kept).
set -u
bin=${DROPSHEET:-./bin/dropsheet}
out=results/convergence
mkdir -p "$out"
csv="$out/band.csv"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
[ -f "$csv" ] || echo "drop,sheet,across,start_a,exit,converged,steps,t_final,err_h_l,err_h_u,err_contact_radius,err_theta_l,err_theta_u,energy,wall_s" > "$csv"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
# stretch DROP.msh (gmsh 2.2) to contact radius S: x, y * S, z / S^2
stretch() {
  awk -v s="$2" '
    /^\$Nodes/ { print; getline; print; n = $1; for (k = 0; k < n; k++) {
                   getline; printf "%s %.17g %.17g %.17g\n", $1, $2 * s, $3 * s, $4 / (s * s) }
                 next }
    { print }' "$1" > "$3"
}
for cfg in ${CONFIGS:-coarse:g2i:0 fine:g2i:0 fine:g3i:0 fine:g4i:2.5 coarse:r2:0 fine:r2f:0}; do
  drop=${cfg%%:*}; rest=${cfg#*:}; sheet=${rest%%:*}; across=${rest#*:}
  stretch meshes/drop_$drop.msh 1.07 "$tmp/drop_${drop}_wide.msh"
  for start in 1 1.07; do
    mesh=meshes/drop_$drop.msh
    [ "$start" = 1 ] || mesh="$tmp/drop_${drop}_wide.msh"
    dir="$tmp/run"
    rm -rf "$dir"
    # sheets r*: the ring transfer (the lens's default; across unused)
    case $sheet in r*) xfer="--contact-transfer ring" ;; *) xfer="--contact-transfer smooth --coupling-across $across" ;; esac
    "$bin" run --model 3d --protocol tension --tension 2 --theta-eq 90 $xfer --drop-mesh "$mesh" \
      --sheet-mesh meshes/sheet_$sheet.msh --t-end 3 \
      --threads ${THREADS:-2} --quiet --out "$dir"
    rc=$?
    s="$dir/summary.json"
    # one row per (drop, sheet, across, start): replace an earlier one
    grep -v "^$drop,$sheet,$across,$start," "$csv" > "$csv.tmp"
    mv "$csv.tmp" "$csv"
    awk -v d=$drop -v sh=$sheet -v ac=$across -v st=$start -v rc=$rc \
        -v c=$(grep -o '"converged": *[a-z]*' "$s" | sed 's/.*: *//') -v steps=$(num steps "$s") \
        -v tf=$(num t_final "$s") -v hl=$(num h_l "$s") -v hu=$(num h_u "$s") \
        -v a=$(num contact_radius "$s") -v tl=$(num theta_l_deg "$s") -v tu=$(num theta_u_deg "$s") \
        -v e=$(num energy "$s") -v w=$(num wall_s "$s") 'BEGIN {
      printf "%s,%s,%s,%s,%s,%s,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.9g,%s\n", d, sh, ac, st, rc, c, steps, tf,
        hl / 0.26792 - 1, hu / 0.80375 - 1, a / 1.03763 - 1, tl - 28.955, tu - 75.522, e, w }' >> "$csv"
    tail -1 "$csv"
  done
done

#!/bin/sh
# Convergence in the sheet's spacing at the contact line (make convergence,
# issue 11): the graded sheets meshes/sheet_g1..g4 (h_cl = 0.1, 0.05,
# 0.025, 0.0125; the far spacing 0.2 under the base's centre), the family
# g1i..g4i (the same with the sheet under the whole base at most 0.1) and
# the uniform sheet_coarse (0.2), r1..r4 (g1i..g4i with the ring at r = 1,
# run with --contact-transfer ring: lens cases only) and r1f..r4f (the same
# at most 0.05 under the base, for the fine droplet) under
#   lens2   Neumann lens, theta_eq 90, T = 2 (exact: theta_u 75.522, ...)
#   lens4   Neumann lens, theta_eq 90, T = 4 (exact from the Neumann triangle)
#   clamped theta_eq 90, d = 0.02 (no exact answer: Richardson on g2..g4)
# for the droplet DROPS (default "coarse"; DROPS="coarse fine" adds the fine
# droplet, ~10x the time) -> results/convergence/
#   runs.csv        one row per run (metrics, exact errors, steps, wall time)
#   orders.csv      observed orders in h_cl of each metric, from g2..g4
#                   (and from g2i..g4i)
#   richardson.csv  clamped: extrapolated metrics and the estimated error
#                   of every run against them, per family
#   <case>_<drop>_<sheet>/summary.json  (shapes deleted: bulk)
# CASES restricts the cases (default "lens2 lens4 clamped"), SHEETS the
# sheets (default "coarse g1 g2 g3 g4 g1i g2i g3i g4i r1 r2 r3 r4").  One run at a time, THREADS (2).
set -u
bin=${DROPSHEET:-./bin/dropsheet}
out=results/convergence
mkdir -p "$out"
runs="$out/runs.csv"
[ -f "$runs" ] || echo "case,drop,sheet,h_cl,exit,converged,steps,t_final,h_l,h_u,contact_radius,theta_l,theta_u,theta_micro,theta_micro_sheet,contact_line_z,volume_rel_error,wall_s" > "$runs"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
hcl() { case $1 in coarse) echo 0.2 ;; g1|g1i|r1|r1f) echo 0.1 ;; g2|g2i|r2|r2f) echo 0.05 ;;
                   g3|g3i|r3|r3f) echo 0.025 ;; g4|g4i|r4|r4f) echo 0.0125 ;; fine) echo 0.1 ;; esac; }
for drop in ${DROPS:-coarse}; do
  for case in ${CASES:-lens2 lens4 clamped}; do
    case $case in
      lens2) args="--model 3d --protocol tension --tension 2 --theta-eq 90" ;;
      lens4) args="--model 3d --protocol tension --tension 4 --theta-eq 90" ;;
      clamped) args="--protocol clamped --thickness 0.02 --theta-eq 90" ;;
    esac
    for sheet in ${SHEETS:-coarse g1 g2 g3 g4 g1i g2i g3i g4i r1 r2 r3 r4}; do
      dir="$out/${case}_${drop}_${sheet}"
      sm=meshes/sheet_$sheet.msh
      # r1..r4: the ring transfer, for the tension model only
      xfer=
      case $case in lens*) xfer="--contact-transfer smooth" ;; esac
      case $sheet in r*) [ $case = clamped ] && continue; xfer="--contact-transfer ring" ;; esac
      "$bin" run $args $xfer --drop-mesh meshes/drop_$drop.msh --sheet-mesh $sm --t-end 2 \
        --threads ${THREADS:-2} --quiet --out "$dir"
      rc=$?
      rm -f "$dir"/*.vtu "$dir"/*.pvd
      s="$dir/summary.json"
      c=$(grep -o '"converged": *[a-z]*' "$s" | sed 's/.*: *//')
      # one row per (case, drop, sheet): replace an earlier one
      grep -v "^$case,$drop,$sheet," "$runs" > "$runs.tmp"
      echo "$case,$drop,$sheet,$(hcl $sheet),$rc,$c,$(num steps $s),$(num t_final $s),$(num h_l $s),$(num h_u $s),$(num contact_radius $s),$(num theta_l_deg $s),$(num theta_u_deg $s),$(num theta_micro_deg $s),$(num theta_micro_sheet_deg $s),$(num contact_line_z $s),$(num volume_rel_error $s),$(num wall_s $s)" >> "$runs.tmp"
      mv "$runs.tmp" "$runs"
      tail -1 "$runs"
    done
  done
done
python3 scripts/convergence_tables.py "$out"

#!/bin/sh
# Droplet on a rigid plane (issue: rigid substrate), make rigid-study:
#   results/rigid/caps.csv      equilibrium caps for 60/90/120 deg, coarse and fine
#   results/rigid/rates.csv     contact-angle relaxation rate vs the linearised law
#   results/rigid/dt_sweep.csv  explicit and semi-implicit steps: exit status, steps
#   results/rigid/extremes.csv  20 and 160 deg
set -u
bin=${DROPSHEET:-./bin/dropsheet}
out=results/rigid
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
cap() { # theta mesh -> exact a h
  awk -v th=$1 'BEGIN { pi = atan2(0, -1); t = th * pi / 180
    a = (2 * sin(t)^3 / ((1 - cos(t))^2 * (2 + cos(t))))^(1/3); printf "%.6f %.6f", a, a * (1 - cos(t)) / sin(t) }'
}
echo "theta_eq,mesh,exit,converged,steps,t_final,wall_s,a,a_exact,a_rel_err,h,h_exact,h_rel_err,theta_micro,theta_macro,min_angle,max_dE_dyn,max_dE_remesh" > "$out/caps.csv"
for mesh in coarse fine; do
  for th in 60 90 120; do
    d="$tmp/c$mesh$th"
    "$bin" run --model 3d --protocol rigid --theta-eq $th --mesh $mesh --t-end 4 --quiet --out "$d"; rc=$?
    s="$d/summary.json"; set -- $(cap $th)
    a=$(num contact_radius $s); h=$(num h_u $s)
    echo "$th,$mesh,$rc,$(num converged $s),$(num steps $s),$(num t_final $s),$(num wall_s $s),$a,$1,$(awk -v a=$a -v e=$1 'BEGIN{print (a-e)/e}'),$h,$2,$(awk -v a=$h -v e=$2 'BEGIN{print (a-e)/e}'),$(num theta_micro_deg $s),$(num theta_macro_deg $s),$(num min_angle_deg $s),$(num max_energy_increase $s),$(num max_energy_increase_remesh $s)" >> "$out/caps.csv"
    tail -1 "$out/caps.csv"
  done
done
# rates: k = 9 (2 + cos th)(th - sin th cos th) / (2 a), start at 90 deg
echo "theta_eq,mesh,rate,rate_theory,rel_diff" > "$out/rates.csv"
for mesh in coarse fine; do
  for th in 60 80 120; do
    d="$tmp/k$mesh$th"
    # long enough for the fit window (30 % .. 3 % of the deviation)
    te=0.8; [ $th = 80 ] && te=0.4; [ $th = 120 ] && te=0.3
    "$bin" run --model 3d --protocol rigid --theta-eq $th --mesh $mesh --dt 0.002 --t-end $te --quiet --out "$d"
    k=$(num relax_rate "$d/summary.json"); set -- $(cap $th)
    kt=$(awk -v th=$th -v a=$1 'BEGIN { pi = atan2(0, -1); t = th * pi / 180; print 9 * (2 + cos(t)) * (t - sin(t) * cos(t)) / (2 * a) }')
    echo "$th,$mesh,$k,$kt,$(awk -v a=$k -v b=$kt 'BEGIN{print a/b-1}')" >> "$out/rates.csv"
    tail -1 "$out/rates.csv"
  done
done
# time-step sweep at theta_eq = 80 from the hemisphere
echo "scheme,mesh,dt,exit,steps,t_final,theta_micro,message" > "$out/dt_sweep.csv"
sweep() { # scheme mesh t_end dt...
  sc=$1; mesh=$2; te=$3; shift 3
  for dt in "$@"; do
    d="$tmp/s$sc$mesh$dt"
    "$bin" run --model 3d --protocol rigid --theta-eq 80 --mesh $mesh --scheme $sc --dt $dt --t-end $te --quiet --out "$d" 2> "$tmp/err"; rc=$?
    s="$d/summary.json"
    echo "$sc,$mesh,$dt,$rc,$(num steps $s),$(num t_final $s),$(num theta_micro_deg $s),\"$(tr -d '\n"' < "$tmp/err" | cut -c1-160)\"" >> "$out/dt_sweep.csv"
    tail -1 "$out/dt_sweep.csv"
  done
}
sweep explicit coarse 0.02 0.0001 0.0002 0.0004 0.0008 0.0016
sweep explicit fine 0.012 0.0001 0.0002 0.0004 0.0008
sweep implicit coarse 0.4 0.01 0.05 0.2 0.4
sweep implicit fine 0.4 0.01 0.05 0.2
echo "theta_eq,exit,converged,steps,t_final,a,a_exact,h,h_exact,theta_micro,theta_macro,min_angle" > "$out/extremes.csv"
for th in 20 160; do
  d="$tmp/x$th"
  "$bin" run --model 3d --protocol rigid --theta-eq $th --t-end 3 --quiet --out "$d"; rc=$?
  s="$d/summary.json"; set -- $(cap $th)
  echo "$th,$rc,$(num converged $s),$(num steps $s),$(num t_final $s),$(num contact_radius $s),$1,$(num h_u $s),$2,$(num theta_micro_deg $s),$(num theta_macro_deg $s),$(num min_angle_deg $s)" >> "$out/extremes.csv"
  tail -1 "$out/extremes.csv"
done

#!/bin/sh
# Speed against accuracy (make speed-accuracy): for each mesh level, the
# error of a quantity with an exact answer against the wall time of one
# step of the enhanced system.
#   free drop, l = 2 decay rate on sphere_1..3 (linear response)
#   rigid substrate, 60 deg cap contact radius on the coarse and fine droplet
#   (from results/rigid/caps.csv and results/bench/step_rigid_*_2t.json)
#   elastic-sheet coupling, Neumann lens h_l on the coarse and fine meshes,
#   and on the graded sheets of make convergence (results/convergence),
#   smooth transfer and ring (sheets r*)
# -> results/speed_accuracy.csv (case, mesh, unknowns, rel_error, s_per_step)
set -u
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
out=results/speed_accuracy.csv
echo "case,mesh,dense_n,rel_error,s_per_step" > "$out.tmp"
for k in 1 2 3; do
  m=meshes/sphere_$k.msh
  "$bin" run --protocol free-drop --mode 2 --amplitude 0.01 --drop-mesh $m --t-end 1e-6 --quiet --out "$tmp/fd$k"
  e=$(num decay_rel_error "$tmp/fd$k/summary.json")
  "$bin" bench --protocol free-drop --mode 2 --amplitude 0.01 --drop-mesh $m --steps 3 > "$tmp/b$k.json"
  echo "free-drop-l2,sphere_$k,$(num dense_n "$tmp/b$k.json"),$e,$(num time_per_step_s "$tmp/b$k.json")" >> "$out.tmp"
  tail -1 "$out.tmp"
done
# rigid 60 deg: the caps of make rigid-study and the step times of make bench
for mesh in coarse fine; do
  e=$(awk -F, -v m=$mesh '$1 == 60 && $2 == m { print $10 }' results/rigid/caps.csv 2>/dev/null)
  b=results/bench/step_rigid_${mesh}_2t.json
  if [ -n "$e" ] && [ -f "$b" ]; then
    echo "rigid-60-radius,drop_$mesh,$(num dense_n $b),$e,$(num time_per_step_s $b)" >> "$out.tmp"
    tail -1 "$out.tmp"
  else
    echo "speed_accuracy: run make rigid-study and make bench first for the rigid points" >&2
  fi
done
# Neumann lens h_l on the sheet (tension protocol): errors of the runs of
# FINE=1 make coupling-study (results/coupling/lens[_fine]_rho1.25*), with
# the default contact-line ellipse (lens-h_l) and the plain disc
# (lens-h_l-disc), step times of the clamped bench
for kern in _line2.5 disc; do
  for mesh in coarse fine; do
    d=results/coupling/lens_rho1.25; [ $mesh = fine ] && d=results/coupling/lens_fine_rho1.25
    name=lens-h_l-disc; [ $kern = disc ] || { d=$d$kern; name=lens-h_l; }
    b=results/bench/step_clamped_${mesh}_2t.json
    if [ -f "$d/summary.json" ] && [ -f "$b" ]; then
      e=$(awk -v h=$(num h_l "$d/summary.json") 'BEGIN { printf "%.6f", h / 0.26792 - 1 }')
      echo "$name,sheet_$mesh,$(num dense_n $b),$e,$(num time_per_step_s $b)" >> "$out.tmp"
      tail -1 "$out.tmp"
    fi
  done
done
# Neumann lens h_l on the graded sheets (make convergence): the error
# against the exact lens and the run's mean wall time per step (the runs'
# own, on the shared machine; not the bench)
if [ -f results/convergence/runs.csv ]; then
  # sheets r*: the ring transfer (lens-h_l-ring), the others the smooth one
  awk -F, 'NR > 1 && $1 == "lens2" && $5 == 0 && $7 > 0 {
    printf "%s,drop_%s+sheet_%s,%d,%.6f,%.6g\n", $3 ~ /^r/ ? "lens-h_l-ring" : "lens-h_l-graded",
      $2, $3, $2 == "fine" ? 4092 : 1037,
      $9 / 0.26792 - 1, $18 / $7 }' \
    results/convergence/runs.csv >> "$out.tmp"
fi
mv "$out.tmp" "$out"

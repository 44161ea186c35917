#!/bin/sh
# The adaptive step and the certified equilibrium against the fixed step
# (issue 23, "the equilibria do not move"): every scene run by the binary
# under test (DROPSHEET, default ./bin/dropsheet, adaptive) and by a
# reference binary of the fixed-step code (BASE, e.g. a build of commit
# debab69), the same options; old and new metrics, steps and wall times
# -> results/stepping/compare.csv.  SCENES=quick: the rigid caps and the
# coarse clamped default only.
#   make stepping-compare BASE=/path/to/old/bin/dropsheet
set -u
NEW_ARGS=${NEW_ARGS:---model 3d}  # the 3D model, which auto would replace on rigid and tension
bin=${DROPSHEET:-./bin/dropsheet}
base=${BASE:?BASE=path of the fixed-step reference binary}
out=results/stepping
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# the reference runs are kept (OLD_CACHE) and not repeated: the old code does not change
old=${OLD_CACHE:-results/stepping/old}
mkdir -p "$out"
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
keys="converged steps t_final wall_s h_l h_u contact_radius theta_l_deg theta_u_deg theta_micro_deg energy"
hdr="scene"
for k in $keys; do hdr="$hdr,${k}_old,${k}_new"; done
echo "$hdr,dt_median_new,equilibrium_residual_new,t_residual_test_new,t_speed_window_test_new" > "$out/compare.csv.tmp"
run() { # name options...
  name=$1; shift
  mkdir -p "$old/$name"
  if [ ! -f "$old/$name/summary.json" ]; then
    "$base" run "$@" --quiet --out "$tmp/old_$name" 2> "$tmp/err_old"
    cp "$tmp/old_$name/summary.json" "$old/$name/summary.json"
  fi
  "$bin" run "$@" $NEW_ARGS --quiet --out "$tmp/new_$name" 2> "$tmp/err_new" || true
  so="$old/$name/summary.json" sn="$tmp/new_$name/summary.json"
  line="$name"
  for k in $keys; do line="$line,$(num $k $so),$(num $k $sn)"; done
  echo "$line,$(num dt_median $sn),$(num equilibrium_residual $sn),$(num t_residual_test $sn),$(num t_speed_window_test $sn)" >> "$out/compare.csv.tmp"
  tail -1 "$out/compare.csv.tmp"
}
for th in 30 45 60 75 90 105 120 135 150; do
  run rigid_$th --protocol rigid --theta-eq $th --mesh coarse
done
run clamped_d0.02_th90 --protocol clamped --theta-eq 90 --thickness 0.02 --mesh coarse
if [ "${SCENES:-all}" != quick ]; then
  for d in 0.01 0.02 0.045; do
    for th in 60 90 120; do
      [ $d = 0.02 ] && [ $th = 90 ] && continue
      run clamped_d${d}_th$th --protocol clamped --thickness $d --theta-eq $th --mesh coarse --t-end 5
    done
  done
  run lens_ring_coarse --protocol tension --tension 2 --theta-eq 90 --mesh coarse
  run lens_smooth_coarse --protocol tension --tension 2 --theta-eq 90 --mesh coarse \
    --contact-transfer smooth --sheet-mesh meshes/sheet_g2i.msh
  run lens_ring_fine --protocol tension --tension 2 --theta-eq 90 --mesh fine
  for lat in clamped controlled free; do
    run uniaxial_$lat --protocol uniaxial --lateral $lat --strain 0.15 --thickness 0.02 \
      --theta-eq 90 --mesh coarse
  done
fi
mv "$out/compare.csv.tmp" "$out/compare.csv"

#!/bin/sh
# The axisymmetric model against exact answers and against the 3D model on
# the same disc (issue 21, item 4; make axisym-study) -> results/axisym/:
#   exact.csv       rigid caps 30..150 deg and the four Neumann lenses,
#                   axisym at the default degree against the exact shapes
#   clamped.csv     the clamped disc R = 2, d x theta_eq (0.01, 0.02, 0.045
#                   x 60, 90, 120): axisym, and where a 3D run exists (D3,
#                   default "0.02"; coarse meshes, meshes/sheet_disc_R2.msh)
#                   the 3D values, their differences and both wall times
# A 3D run whose summary.json is already in results/axisym/3d_* is reused
# (FORCE=1 reruns); only summary.json is kept of it.
set -u
bin=${DROPSHEET:-./bin/dropsheet}
out=results/axisym
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }

echo "case,theta_eq,tension,contact_radius,h_u,h_l,theta_u_deg,theta_l_deg,equilibrium_residual,steps,wall_s" > "$out/exact.csv.tmp"
for th in 30 45 60 75 90 105 120 135 150; do
  "$bin" run --protocol rigid --theta-eq $th --quiet --out "$tmp/r$th" || echo "axisym_study: rigid $th failed" >&2
  s="$tmp/r$th/summary.json"
  echo "rigid,$th,,$(num contact_radius $s),$(num h_u $s),$(num h_l $s),$(num theta_u_deg $s),$(num theta_l_deg $s),$(num equilibrium_residual $s),$(num steps $s),$(num wall_s $s)" >> "$out/exact.csv.tmp"
done
for c in "2 90" "4 90" "2 60" "2 120"; do
  set -- $c
  "$bin" run --protocol tension --tension $1 --theta-eq $2 --quiet --out "$tmp/l" || echo "axisym_study: lens $c failed" >&2
  s="$tmp/l/summary.json"
  echo "lens,$2,$1,$(num contact_radius $s),$(num h_u $s),$(num h_l $s),$(num theta_u_deg $s),$(num theta_l_deg $s),$(num equilibrium_residual $s),$(num steps $s),$(num wall_s $s)" >> "$out/exact.csv.tmp"
done
mv "$out/exact.csv.tmp" "$out/exact.csv"

keys="h_l h_u contact_radius theta_l_deg theta_u_deg theta_micro_deg focal_length"
hdr="d,theta_eq"
for k in $keys; do hdr="$hdr,ax_$k,3d_$k,diff_$k"; done
echo "$hdr,ax_residual,ax_wall_s,3d_converged,3d_wall_s" > "$out/clamped.csv.tmp"
for d in 0.01 0.02 0.045; do
  for th in 60 90 120; do
    "$bin" run --protocol clamped --sheet-shape disc --thickness $d --theta-eq $th --quiet \
      --out "$tmp/a" || echo "axisym_study: axisym d $d theta $th failed" >&2
    a="$tmp/a/summary.json"
    t="$out/3d_coarse_d${d}_th${th}.json"
    case " ${D3:-0.02} " in *" $d "*)
      if [ -n "${FORCE:-}" ] || [ ! -f "$t" ]; then
        "$bin" run --model 3d --protocol clamped --sheet-shape disc --thickness $d --theta-eq $th \
          --mesh coarse --threads ${THREADS:-1} --quiet --out "$tmp/3d" && cp "$tmp/3d/summary.json" "$t"
      fi ;;
    esac
    row="$d,$th"
    for k in $keys; do
      va=$(num $k "$a"); v3=""; df=""
      if [ -f "$t" ]; then
        v3=$(num $k "$t")
        df=$(awk -v a="$va" -v b="$v3" -v k=$k 'BEGIN { if (k ~ /deg/) printf "%.4f", b - a; else printf "%.5f", (b - a) / a }')
      fi
      row="$row,$va,$v3,$df"
    done
    c3=""; w3=""
    [ -f "$t" ] && c3=$(grep -o '"converged": *[a-z]*' "$t" | sed 's/.*: *//') && w3=$(num wall_s "$t")
    echo "$row,$(num equilibrium_residual $a),$(num wall_s $a),$c3,$w3" >> "$out/clamped.csv.tmp"
  done
done
mv "$out/clamped.csv.tmp" "$out/clamped.csv"
echo "axisym_study: $out/exact.csv $out/clamped.csv (differences: 3D - axisym, relative for lengths, degrees for angles)"

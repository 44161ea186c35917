#!/bin/sh
# model_choice.sh -- --model auto picks the axisymmetric model where it
# answers the question and the 3D model otherwise (src/model.c, issue 21),
# and summary.json says which and why; the axisymmetric runs write their
# outputs (profile.csv, stress_profile.csv with the 3D writer's columns).
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
str() { sed -n "s/^  \"$1\": *\"\(.*\)\",*$/\1/p" "$2" | head -1; }
num() { sed -n "s/^  \"$1\": *\([-0-9.eE+a-z]*\).*/\1/p" "$2" | head -1; }
# picks NAME MODEL REASON_PART ARGS...: run, then check model and reason
picks() {
  name=$1 want=$2 part=$3
  shift 3
  "$bin" run "$@" --quiet --out "$tmp/$name"
  rc=$?
  s="$tmp/$name/summary.json"
  m=$(str model "$s") r=$(str model_reason "$s")
  case "$r" in *"$part"*) ok=1 ;; *) ok=0 ;; esac
  if [ $rc -eq 0 ] && [ "$m" = "$want" ] && [ $ok -eq 1 ]; then
    echo "PASS model_auto_$name: $m ($r)"
  else
    echo "FAIL model_auto_$name: exit $rc, model '$m' (want $want), reason '$r' (want '$part')"
  fi
}
picks rigid axisym "rigid plane" --protocol rigid --theta-eq 60
picks tension axisym "tension sheet" --protocol tension --tension 2
picks clamped_disc axisym "clamped" --protocol clamped --sheet-shape disc
picks isotropic_disc axisym "isotropic" --protocol isotropic --sheet-shape disc --strain 0.1
picks clamped_square 3d "square sheet" --protocol clamped --t-end 0.004
picks rigid_dynamics 3d "--t-end" --protocol rigid --t-end 0.004
picks rigid_forced_3d 3d "--model 3d" --model 3d --protocol rigid --t-end 0.004

# the axisymmetric outputs: the certificate, the meridians, the stress columns
s="$tmp/clamped_disc/summary.json"
res=$(num equilibrium_residual "$s") fs=$(num force_scale "$s") conv=$(num converged "$s")
awk -v r="$res" -v f="$fs" -v c="$conv" 'BEGIN { ok = c == "true" && r + 0 <= 1e-10 * f
  printf "%s model_axisym_certificate: converged %s, equilibrium_residual %s <= 1e-10 x force_scale %s\n", ok ? "PASS" : "FAIL", c, r, f }'
p="$tmp/clamped_disc/profile.csv"
np=$(awk -F, 'NR > 1 { n[$1]++ } END { printf "%d %d %d", n[0], n[1], n[2] }' "$p")
[ "$(head -1 "$p")" = "part,r,z" ] && [ "$np" = "201 201 201" ] && ok=PASS || ok=FAIL
echo "$ok model_axisym_profile: profile.csv 'part,r,z', points per part (cap, base, outside) $np"
st="$tmp/clamped_disc/stress_profile.csv"
[ "$(head -1 "$st")" = "r,T_rr,T_phiphi,area,triangles" ] && [ "$(wc -l < "$st")" -eq 41 ] && ok=PASS || ok=FAIL
echo "$ok model_axisym_stress_profile: $(head -1 "$st"), $(($(wc -l < "$st") - 1)) bins"
[ ! -f "$tmp/rigid/stress_profile.csv" ] && [ -f "$tmp/rigid/profile.csv" ] && ok=PASS || ok=FAIL
echo "$ok model_axisym_rigid_outputs: profile.csv, no sheet stress on the plane"

# bench: 3D steps unless asked for the axisymmetric solve
"$bin" bench --protocol rigid --model axisym --steps 2 > "$tmp/b.json"
grep -q '"model": "axisym"' "$tmp/b.json" && grep -q '"time_to_equilibrium_s"' "$tmp/b.json" && ok=PASS || ok=FAIL
echo "$ok model_bench_axisym: $(tr -d '\n' < "$tmp/b.json" | cut -c1-160)"

#!/bin/sh
# The solvers of the enhanced system (src/system.c, docs/model.md): every
# solve, fresh or reusing, is accepted only at backward error 1e-12, so the
# default solver (kept factors preconditioning GMRES, refactored by the cost
# model) and --factor fresh (an LU every solve) must agree in h_l, h_u, the
# contact radius and the energy at t_end to 1e-8 relative, on every
# substrate: rigid, clamped, isotropic, uniaxial with clamped, controlled and
# free lateral edges (short coarse runs; the stretching scenes start
# stretching at t = 0.02; the free lateral edges, whose slack start-up makes
# the sheet solves slow, only the first two steps).  The share of solves that reused factors is
# printed.  Then the mixed path: --lu mixed must agree with --lu double the
# same way, and with its refinement allowed no correction
# (DROPSHEET_MIXED_MAXIT=0, a test hook) every fresh solve must fall back to
# the double LU and still give the double result.
bin=${DROPSHEET:-./bin/dropsheet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
# compare NAME A B EXTRA-CONDITION-TEXT: largest relative difference of h_l,
# h_u, contact radius, energy; prints PASS/FAIL and the solver counts of B
compare() {
  name=$1 a=$2 b=$3
  if [ ! -f "$a" ] || [ ! -f "$b" ]; then
    echo "FAIL $name: no summary.json"
    return
  fi
  awk -v name="$name" \
      -v x1="$(num h_l $a)" -v x2="$(num h_l $b)" -v y1="$(num h_u $a)" -v y2="$(num h_u $b)" \
      -v r1="$(num contact_radius $a)" -v r2="$(num contact_radius $b)" \
      -v e1="$(num energy $a)" -v e2="$(num energy $b)" \
      -v nf="$(num factorisations_fresh $b)" -v nr="$(num solves_reusing_factors $b)" \
      -v gi="$(num gmres_iterations $b)" -v gm="$(num gmres_iterations_max $b)" \
      -v ms="$(num mixed_solves $b)" -v mc="$(num mixed_corrections $b)" \
      -v mf="$(num mixed_fallbacks $b)" -v need="$4" 'function rel(p, q) {
      if (p == "" || q == "") { bad = 1; return 1 }
      d = q + 0 == 0 ? p - q : (p - q) / q  # h_l = 0 on the rigid plane: absolute
      return d < 0 ? -d : d }
    BEGIN {
      bad = 0; d = 0
      v = rel(x2, x1); if (v > d) d = v
      v = rel(y2, y1); if (v > d) d = v
      v = rel(r2, r1); if (v > d) d = v
      v = rel(e2, e1); if (v > d) d = v
      ok = !bad && d < 1e-8
      if (need == "fallback") ok = ok && ms > 0 && mf == ms
      if (need == "mixed") ok = ok && ms > 0 && mf == 0
      if (need == "reuses") ok = ok && nr > nf
      n = nf + nr; share = n > 0 ? 100 * nr / n : 0; per = nr > 0 ? gi / nr : 0
      printf "%s %s: largest relative difference %.2e (< 1e-8) in h_l, h_u, a, energy; %d of %d solves reused factors (%.0f %%), GMRES %d iterations (%.1f per reusing solve, at most %d); mixed: %d solves, %d corrections, %d fallbacks\n",
        ok ? "PASS" : "FAIL", name, d, nr, n, share, gi, per, gm, ms, mc, mf
    }'
}
run() { # out-name args...
  o=$1; shift
  "$bin" run "$@" --mesh coarse --quiet --out "$tmp/$o" || echo "FAIL factor_reuse_$o: exit status $?"
}
stretch="--t-relax 0.02 --t-end 0.06"
for scene in "rigid --model 3d --protocol rigid --theta-eq 60 --t-end 0.1" \
             "clamped --protocol clamped --thickness 0.02 --t-end 0.1" \
             "isotropic --protocol isotropic --thickness 0.02 --strain 0.05 $stretch" \
             "uniaxial_clamped --protocol uniaxial --lateral clamped --strain 0.15 $stretch" \
             "uniaxial_controlled --protocol uniaxial --lateral controlled --strain 0.15 $stretch" \
             "uniaxial_free --protocol uniaxial --lateral free --strain 0.15 --t-end 0.012"; do
  set -- $scene
  name=$1; shift
  run "${name}_fresh" "$@" --factor fresh
  run "${name}_default" "$@"
  compare "factor_reuse_${name}_default_vs_fresh" "$tmp/${name}_fresh/summary.json" \
    "$tmp/${name}_default/summary.json" ""
done
# Reuse must really run where the cost model says it pays: with --lu double
# a fresh coarse solve costs ~10 GMRES iterations (src/system_solve.c), the rigid
# plane's reusing solves need ~7, so most solves must reuse.  (With the
# default --lu mixed a fresh solve costs ~6 and the coarse sheet scenes above
# rightly factor every solve; the old test's rigid "more reuses than fresh"
# claim moved here.)  At the fixed step of the old default (0.0045): the
# adaptive step covers t = 0.1 in 6 steps whose matrices change too much for
# reuse to pay, which the cost model rightly sees.
run rigid_double_fresh --model 3d --protocol rigid --theta-eq 60 --t-end 0.1 --dt 0.0045 --lu double --factor fresh
run rigid_double --model 3d --protocol rigid --theta-eq 60 --t-end 0.1 --dt 0.0045 --lu double
compare factor_reuse_rigid_double_reuses "$tmp/rigid_double_fresh/summary.json" \
  "$tmp/rigid_double/summary.json" reuses
# the mixed path, and its fallback forced inside a run
clamped="--protocol clamped --thickness 0.02 --t-end 0.1"
run clamped_double $clamped --lu double
run clamped_mixed $clamped --lu mixed
compare lu_mixed_vs_double_clamped "$tmp/clamped_double/summary.json" \
  "$tmp/clamped_mixed/summary.json" mixed
DROPSHEET_MIXED_MAXIT=0 run clamped_fallback $clamped --lu mixed
compare lu_mixed_forced_fallback_gives_double "$tmp/clamped_double/summary.json" \
  "$tmp/clamped_fallback/summary.json" fallback

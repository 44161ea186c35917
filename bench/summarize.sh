#!/bin/sh
# Tables of results/bench/*.json -> results/bench/summary.md (run by make bench).
out=results/bench
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
strv() { sed -n "s/.*\"$1\": *\"\([^\"]*\)\".*/\1/p" "$2" | head -1; }
cpu=$(sed -n 's/^model name[^:]*: *//p' /proc/cpuinfo 2>/dev/null | head -1)
{
  echo "# Benchmarks (regenerate with make bench; this machine is shared and noisy)"
  echo
  echo "CPU: ${cpu:-unknown}, $(nproc) processors, load average at the summary $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null);"
  echo "OpenMP wait policy: ${OMP_WAIT_POLICY:-default (unset)}$([ -n "${GOMP_SPINCOUNT:-}" ] && echo ", GOMP_SPINCOUNT=$GOMP_SPINCOUNT");"
  lf=$(ls "$out"/lu/lu_random_n*_1t_default.json 2>/dev/null | head -1)
  echo "OpenBLAS core: $([ -n "$lf" ] && strv blas_core "$lf")$([ -n "${OPENBLAS_CORETYPE:-}" ] && echo " (OPENBLAS_CORETYPE=$OPENBLAS_CORETYPE)"). Thread counts per row."
  echo
  echo "## Stokes assembly of X and Y (kernels/stokes_panel.c)"
  echo
  echo "| mesh | threads | tuned s | reference s | speed-up | evals/s | GFLOP/s | DGEMM GFLOP/s |"
  echo "|---|---|---|---|---|---|---|---|"
  for f in "$out"/assembly_*_detail.json; do
    [ -f "$f" ] || continue
    t=$(num tuned_s "$f"); r=$(num ref_s "$f")
    printf "| %s | %s | %s | %s | %.1f | %s | %s | %s |\n" "$(sed -n 's/.*"mesh": *"\([^"]*\)".*/\1/p' "$f")" \
      "$(num threads "$f")" "$t" "$r" "$(awk -v a=$r -v b=$t 'BEGIN{print a/b}')" \
      "$(num tuned_evals_per_s "$f")" "$(num tuned_gflops "$f")" "$(num dgemm_gflops "$f")"
  done
  echo
  echo "## Time per step (dropsheet bench), seconds"
  echo
  echo "Per step: breakdown of the step (assembly = Stokes X, Y; K build = the enhanced system's"
  echo "K and b, part of rest; factor+solve = enhanced_system_solve).  Timed in the same process"
  echo "on copies of the last step's own K (best of 3): LAPACKE dgetrf, the own LU, the mixed"
  echo "path to double accuracy, dgemm at the same order.  Reuse: solves that reused kept"
  echo "factors (GMRES), of all solves, and GMRES iterations per reusing solve."
  echo
  echo "| protocol | mesh | threads | dense n | per step | assembly | sheet | factor+solve | rest | K build | dgetrf of K | own LU | mixed | dgemm GF/s | step / dgetrf | reuse | GMRES it. | LU path |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for f in "$out"/step_*.json; do
    [ -f "$f" ] || continue
    ts=$(num time_per_step_s "$f"); dg=$(num dgetrf_s "$f")
    nf=$(num factorisations_fresh "$f"); nr=$(num solves_reusing_factors "$f"); gi=$(num gmres_iterations "$f")
    path=$(tr -d '\n' < "$f" | sed -n 's/.*"lu_plan": *{[^}]*"path": *"\([^"]*\)".*/\1/p')
    printf "| %s | %s | %s | %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.0f | %.2f | %s/%s | %s | %s |\n" \
      "$(sed -n 's/.*"protocol": *"\([^"]*\)".*/\1/p' "$f")" "$(sed -n 's/.*"mesh": *"\([^"]*\)".*/\1/p' "$f")" \
      "$(num threads "$f")" "$(num dense_n "$f")" "$ts" "$(num assembly_s "$f")" "$(num sheet_s "$f")" \
      "$(num factor_s "$f")" "$(num other_s "$f")" "$(num system_assembly_s "$f")" "$dg" \
      "$(num lu_s "$f")" "$(num lu_mixed_s "$f")" "$(num dgemm_gflops "$f")" \
      "$(awk -v a="$ts" -v b="$dg" 'BEGIN{ if (b > 0) print a / b; else print 0 }')" "$nr" "$((nf + nr))" \
      "$(awk -v a="$gi" -v b="$nr" 'BEGIN{ if (b > 0) printf "%.1f", a / b; else printf "0" }')" "${path:-?}"
  done
  if [ -f "$out/sheet_chol.jsonl" ]; then
    echo
    echo "## The sheet's sparse Cholesky: own against CHOLMOD, same matrix (bench/bench_sheet_chol.c)"
    echo
    echo "The Newton matrix of the clamped sheet at a droplet-like state, factor + one solve,"
    echo "best of 3, the two interleaved in one process; analyse: once per run."
    echo
    echo "| sheet | n | own analyse | CHOLMOD analyse | own factor | CHOLMOD factor | own solve | CHOLMOD solve | own / CHOLMOD (factor+solve) | entries of L own / CHOLMOD |"
    echo "|---|---|---|---|---|---|---|---|---|---|"
    while IFS= read -r l; do
      f="$out/.sheet_chol_line"; echo "$l" > "$f"
      printf "| %s | %s | %.4f | %.4f | %.4f | %.4f | %.5f | %.5f | %.2f | %.2e / %.2e |\n" \
        "$(sed -n 's/.*"mesh": *"\([^"]*\)".*/\1/p' "$f")" "$(num n "$f")" "$(num own_analyse_s "$f")" \
        "$(num cholmod_analyse_s "$f")" "$(num own_factor_s "$f")" "$(num cholmod_factor_s "$f")" \
        "$(num own_solve_s "$f")" "$(num cholmod_solve_s "$f")" "$(num own_over_cholmod "$f")" \
        "$(num own_factor_entries "$f")" "$(num cholmod_factor_entries "$f")"
      rm -f "$f"
    done < "$out/sheet_chol.jsonl"
  if [ -f "$out/lu_summary.md" ]; then
    echo
    echo "## Dense LU, 1 and 2 threads side by side (from lu_summary.md)"
    echo
    sed -n '/^### 1 and 2 threads side by side/,/^### Every point/p' "$out/lu_summary.md" | sed '1d;$d'
  fi
  if [ -f "$out/make_run_default.json" ]; then
    echo
    echo "Default scene (make run's command), one run: $(num mean "$out/make_run_default.json") s"
  fi
} > "$out/summary.md"
cat "$out/summary.md"

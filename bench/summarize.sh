#!/bin/sh
# Tables of results/bench/*.json -> results/bench/summary.md (run by make bench).
out=results/bench
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }
{
  echo "# Benchmarks (regenerate with make bench; this machine is shared and noisy)"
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
  echo "| protocol | mesh | threads | dense n | per step | assembly | sheet | factor+solve | rest | bare dgetrf | step / dgetrf |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for f in "$out"/step_*.json; do
    [ -f "$f" ] || continue
    ts=$(num time_per_step_s "$f"); dg=$(num dgetrf_s "$f")
    printf "| %s | %s | %s | %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.2f |\n" \
      "$(sed -n 's/.*"protocol": *"\([^"]*\)".*/\1/p' "$f")" "$(sed -n 's/.*"mesh": *"\([^"]*\)".*/\1/p' "$f")" \
      "$(num threads "$f")" "$(num dense_n "$f")" "$ts" "$(num assembly_s "$f")" "$(num sheet_s "$f")" \
      "$(num factor_s "$f")" "$(num other_s "$f")" "$dg" "$(awk -v a=$ts -v b=$dg 'BEGIN{print a/b}')"
  done
  if [ -f "$out/make_run_default.json" ]; then
    echo
    echo "Default scene (make run's command), one run: $(num mean "$out/make_run_default.json") s"
  fi
} > "$out/summary.md"
cat "$out/summary.md"

#!/bin/sh
# Dense LU benchmark (kernels/dense_lu.c, docs/kernels.md) -> results/bench/lu/,
# results/bench/lu_summary.md, results/figures/lu_rates.png.
# Usage: bench/run_bench_lu.sh [DROPSHEET]   (make bench runs it; ~3-5 min on 2 idle cores)
# LU_REPS (default 3) repetitions per process, LU_SIZES the orders of the random matrices,
# LU_CONDITIONS (default "default busy") the conditions of every point:
#   default   the environment as it is (OMP_WAIT_POLICY as the user has it)
#   passive   OMP_WAIT_POLICY=passive
#   busy      a busy loop pinned on the last processor beside the benchmark
#             (another job on the second core), killed after the point
#
# Every point is one `dropsheet bench-lu` process: the tuned LU, the mixed-precision
# solve and LAPACKE dgetrf on copies of one matrix, best of REPS interleaved repetitions
# (same process, so a shared machine's load falls on all of them alike).  hyperfine
# times the whole process (matrix set-up included) and keeps the program's JSON.
#   lu_<matrix>_n<N>_<T>t.json            the program's JSON (times, GFLOP/s, backward errors)
#   hyperfine_lu_<matrix>_n<N>_<T>t.json  hyperfine over that process
#   model_n<N>.json                       bench_lu_model: the tuned LU's pieces timed in CPU
#                                         time on one thread, its schedule replayed on 2 free
#                                         cores (what a 2-thread run takes on an idle machine)
# Usage note: BUILD (default build) holds bench/bench_lu_model.
set -eu
build=${BUILD:-build}
ds=${1:-./bin/dropsheet}
out=results/bench/lu
reps=${LU_REPS:-3}
sizes=${LU_SIZES:-500 1037 2000 4092 6000}
mkdir -p "$out" results/figures
command -v hyperfine >/dev/null 2>&1 || {
  echo "run_bench_lu: hyperfine not found (make deps-bench installs it)" >&2
  exit 1
}
num() { sed -n "s/.*\"$1\": *\([-0-9.eE+]*\).*/\1/p" "$2" | head -1; }

conditions=${LU_CONDITIONS:-default busy}
last_cpu=$(( $(nproc) - 1 ))
point() { # matrix n threads [extra options]; $cond: the condition
  m=$1 n=$2 t=$3
  shift 3
  tag="${m}_n${n}_${t}t_${cond}"
  busy=
  case $cond in
    passive) export OMP_WAIT_POLICY=passive ;;
    busy) taskset -c "$last_cpu" sh -c 'while :; do :; done' & busy=$! ;;
  esac
  hyperfine --runs 1 --output "$out/lu_$tag.json.tmp" --export-json "$out/hyperfine_lu_$tag.json.tmp" \
    "$ds bench-lu --n $n --threads $t --matrix $m --reps $reps $*" > /dev/null
  [ -n "$busy" ] && kill "$busy"
  [ "$cond" = passive ] && unset OMP_WAIT_POLICY
  mv "$out/lu_$tag.json.tmp" "$out/lu_$tag.json"
  mv "$out/hyperfine_lu_$tag.json.tmp" "$out/hyperfine_lu_$tag.json"
  f="$out/lu_$tag.json"
  echo "lu $tag: own/dgetrf $(awk -v a="$(num dgetrf_s "$f")" -v b="$(num lu_s "$f")" 'BEGIN{printf "%.2f", a/b}')," \
       "mixed/dgetrf $(awk -v a="$(num dgetrf_s "$f")" -v b="$(num lu_mixed_s "$f")" 'BEGIN{printf "%.2f", a/b}')," \
       "bound fractions own $(num lu_bound_fraction "$f") mixed $(num mixed_bound_fraction "$f")"
}

if [ -z "${LU_PLOT_ONLY:-}" ]; then # LU_PLOT_ONLY=1: table and figure from the existing JSON
for cond in $conditions; do
for n in $sizes; do
  for t in 1 2; do
    point random "$n" "$t"
  done
done
done
cond=default
for n in $sizes; do
  [ -n "${LU_PLOT_ONLY:-}" ] && break
  "$build/bench/bench_lu_model" "$n" "$reps" 2 > "$out/model_n$n.json.tmp"
  mv "$out/model_n$n.json.tmp" "$out/model_n$n.json"
done
# the enhanced system itself: coarse (n = 1037) and fine (n = 4092) clamped scene
for t in 1 2; do
  point enhanced 1037 "$t" --mesh coarse
  point enhanced 4092 "$t" --mesh fine
done
fi
strv() { sed -n "s/.*\"$1\": *\"\([^\"]*\)\".*/\1/p" "$2" | head -1; }

# ---- table and figure ----
csv="$out/lu_rates.csv"
echo "matrix,n,threads,dgetrf_s,lu_s,lu_mixed_s,dgemm_gflops,dgetrf_gflops,lu_gflops,lu_mixed_gflops,own_over_dgetrf,mixed_over_dgetrf,corrections,be_dgetrf,be_lu,be_mixed,condition,sgemm_gflops,lu_bound_fraction,mixed_bound_fraction,dgetrf_bound_fraction,wait_policy,fastest" > "$csv"
for f in "$out"/lu_random_n*_*t_*.json "$out"/lu_enhanced_n*_*t_*.json; do
  [ -f "$f" ] || continue
  m=$(strv matrix "$f")
  c=$(basename "$f" .json); c=${c##*t_}
  d=$(num dgetrf_s "$f"); l=$(num lu_s "$f"); x=$(num lu_mixed_s "$f")
  echo "$m,$(num n "$f"),$(num threads "$f"),$d,$l,$x,$(num dgemm_gflops "$f"),$(num dgetrf_gflops "$f"),$(num lu_gflops "$f"),$(num lu_mixed_gflops "$f"),$(awk -v a="$d" -v b="$l" 'BEGIN{print a/b}'),$(awk -v a="$d" -v b="$x" 'BEGIN{print a/b}'),$(num mixed_corrections "$f"),$(num backward_error_dgetrf "$f"),$(num backward_error_lu "$f"),$(num backward_error_mixed "$f"),$c,$(num sgemm_gflops "$f"),$(num lu_bound_fraction "$f"),$(num mixed_bound_fraction "$f"),$(num dgetrf_bound_fraction "$f"),$(strv wait_policy "$f"),$(strv fastest "$f")"
done > "$csv.body"
sort -t, -k17,17 -k1,1 -k3,3n -k2,2n "$csv.body" >> "$csv"
rm -f "$csv.body"

{
  echo "# Dense LU against OpenBLAS dgetrf (regenerate with make bench)"
  echo
  echo "One process per row, best of $reps interleaved repetitions; flops 2n^3/3. The machine is"
  echo "shared with other jobs: compare the ratios, which come from one process each."
  echo "dgemm = OpenBLAS DGEMM (n x 512)(512 x n) on all threads, the update's shape at full width."
  echo "Backward errors |b - Ax|/(|A||x| n eps); the mixed solve refines to 1e-12 normwise."
  echo
  f1=$(ls "$out"/lu_random_n*_1t_default.json 2>/dev/null | head -1)
  echo "CPU: $([ -n "$f1" ] && strv cpu "$f1"), $(nproc) processors; OpenBLAS core $([ -n "$f1" ] && strv blas_core "$f1")$([ -n "${OPENBLAS_CORETYPE:-}" ] && echo " (OPENBLAS_CORETYPE=$OPENBLAS_CORETYPE)");"
  echo "wait policy of the default condition: $([ -n "$f1" ] && strv wait_policy "$f1"); conditions: $conditions"
  echo "(busy = a busy loop pinned on processor $last_cpu beside the benchmark; passive = OMP_WAIT_POLICY=passive)."
  echo "Bound fractions: (2n^3/3 / GEMM rate of the precision, measured in the same process) / time."
  echo
  echo "### 1 and 2 threads side by side (seconds, best of $reps; speed-up = 1-thread / 2-thread time)"
  echo
  echo "| condition | matrix | n | own 1t | own 2t | own speed-up | mixed 1t | mixed 2t | mixed speed-up | dgetrf 1t | dgetrf 2t | dgetrf speed-up | own/dgetrf 2t | fastest 2t |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  tail -n +2 "$csv" | awk -F, '{k=$17 "|" $1 "|" $2; if ($3 == 1) { o1[k]=$5; m1[k]=$6; d1[k]=$4 } else { o2[k]=$5; m2[k]=$6; d2[k]=$4; fa[k]=$23 } ks[k]=1 }
    END { for (k in ks) if ((k in o1) && (k in o2)) { split(k, a, "|");
      printf "| %s | %s | %d | %.4f | %.4f | %.2f | %.4f | %.4f | %.2f | %.4f | %.4f | %.2f | %.2f | %s |\n", a[1], a[2], a[3],
        o1[k], o2[k], o1[k]/o2[k], m1[k], m2[k], m1[k]/m2[k], d1[k], d2[k], d1[k]/d2[k], d2[k]/o2[k], fa[k] } }' | sort -t'|' -k2,2 -k3,3 -k4,4n
  echo
  echo "### Every point"
  echo
  echo "| condition | matrix | n | threads | dgetrf s | own s | mixed s | own/dgetrf | mixed/dgetrf | dgemm GF/s | sgemm GF/s | own bound fraction | mixed bound fraction | dgetrf bound fraction | corrections | be dgetrf | be own | be mixed |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  tail -n +2 "$csv" | awk -F, '{printf "| %s | %s | %d | %d | %.4f | %.4f | %.4f | %.2f | %.2f | %.1f | %.1f | %.2f | %.2f | %.2f | %d | %.2g | %.2g | %.2g |\n",
    $17, $1, $2, $3, $4, $5, $6, $11, $12, $7, $18, $19, $20, $21, $13, $14, $15, $16}'
  echo
  echo "Schedule model (bench/bench_lu_model.c): the tuned LU's pieces timed in CPU time on one"
  echo "thread, replayed on 2 free cores -- what the 2-thread run takes when no other job runs."
  echo
  echo "| n | nb | own 1-thread CPU s | own GF/s | modelled 2 threads s | modelled GF/s | speed-up | dgetrf 1-thread CPU s | dgetrf GF/s |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for n in $sizes; do
    f="$out/model_n$n.json"
    [ -f "$f" ] || continue
    c=$(num lu_cpu_1t_s "$f")
    echo "| $n | $(num nb "$f") | $c | $(awk -v n="$n" -v t="$c" 'BEGIN{printf "%.1f", 2*n*n*n/3/t*1e-9}') | $(num lu_model_s "$f") | $(num lu_model_gflops "$f") | $(num model_speedup "$f") | $(num dgetrf_cpu_1t_s "$f") | $(num dgetrf_1t_gflops "$f") |"
  done
} > results/bench/lu_summary.md
cat results/bench/lu_summary.md

mcsv="$out/lu_model.csv"
echo "n,lu_model_gflops,lu_1t_cpu_gflops,dgetrf_1t_cpu_gflops" > "$mcsv"
for n in $sizes; do
  f="$out/model_n$n.json"
  [ -f "$f" ] || continue
  echo "$n,$(num lu_model_gflops "$f"),$(awk -v n="$n" -v t="$(num lu_cpu_1t_s "$f")" 'BEGIN{print 2*n*n*n/3/t*1e-9}'),$(num dgetrf_1t_gflops "$f")" >> "$mcsv"
done
command -v gnuplot >/dev/null 2>&1 || { echo "run_bench_lu: gnuplot not found, no figure" >&2; exit 0; }
gnuplot <<GP
set terminal pngcairo size 1200,500 font ",11"
set output "results/figures/lu_rates.png"
set termoption noenhanced
set datafile separator ","
set multiplot layout 1,2 title "Dense LU on this machine (shared, best of $reps): random matrices, GFLOP/s = (2n^3/3)/t"
set xlabel "n"; set ylabel "GFLOP/s"; set grid; set key top left; set logscale x
set xrange [400:7000]
do for [t=1:2] {
  set title sprintf("%d thread%s (wall time; the other jobs' load is in it)", t, t > 1 ? "s" : "")
  plot "< awk -F, -v t=".t." 'NR>1 && \$1==\"random\" && \$3==t && \$17==\"default\"' $csv" u 2:9 w lp pt 7 lw 2 t "own LU", \
       "" u 2:10 w lp pt 5 t "mixed (single LU + refinement)", \
       "" u 2:8 w lp pt 9 t "OpenBLAS dgetrf", \
       "" u 2:7 w l dt 2 lw 2 t "OpenBLAS dgemm (n x 512 x n)", \
       "$mcsv" u 1:(t == 1 ? \$3 : \$2) w lp pt 6 lw 2 dt 3 t (t == 1 ? "own LU, CPU time" : "own LU, schedule model on 2 free cores"), \
       "$mcsv" u 1:(t == 1 ? \$4 : 1/0) w lp pt 8 dt 3 t (t == 1 ? "dgetrf, CPU time" : "")
}
unset multiplot
GP
echo "figure: results/figures/lu_rates.png"

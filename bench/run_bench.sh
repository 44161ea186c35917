#!/bin/sh
# Benchmarks -> results/bench/ (make bench).  Usage: bench/run_bench.sh BUILD
# Each section times one kernel or driver; keep the whole script under ~3 min.
set -eu
build=${1:-build}
out=results/bench
mkdir -p "$out"
command -v hyperfine >/dev/null 2>&1 || {
  echo "run_bench: hyperfine not found (make deps-bench installs it)" >&2
  exit 1
}

# ---- Stokes assembly, kernels/stokes_panel.c (docs/kernels.md) ----
# assembly_<mesh>_<T>t.json        hyperfine over whole runs (read mesh, first
#                                  call with page faults, 3 timed calls)
# assembly_<mesh>_<T>t_detail.json the program's own JSON: best/median call,
#                                  reference twin, evaluations/s, GFLOP/s, DGEMM
for mesh in drop_coarse drop_fine; do
  for thr in 1 2; do
    tag="${mesh}_${thr}t"
    OMP_NUM_THREADS=$thr "$build/bench/bench_assembly" "meshes/$mesh.msh" 5 \
      > "$out/assembly_${tag}_detail.json.tmp"
    mv "$out/assembly_${tag}_detail.json.tmp" "$out/assembly_${tag}_detail.json"
    OMP_NUM_THREADS=$thr hyperfine --warmup 1 --runs 5 \
      --export-json "$out/assembly_$tag.json.tmp" \
      "$build/bench/bench_assembly meshes/$mesh.msh 3 --only tuned" > /dev/null
    mv "$out/assembly_$tag.json.tmp" "$out/assembly_$tag.json"
    echo "assembly $tag: $(tr -d '\n ' < "$out/assembly_${tag}_detail.json")"
  done
done

# ---- ring kernels and the axisymmetric operators (kernels/ring_kernel.c,
# src/axisym_bem.c; docs/axisym_bem.md): ns per kernel evaluation (tuned and
# twin), seconds per assembly and per enhanced solve at 32/64/128 elements
for thr in 1 2; do
  OMP_NUM_THREADS=$thr "$build/bench/bench_ring_kernel" 5 > "$out/ring_kernel_${thr}t.json.tmp"
  mv "$out/ring_kernel_${thr}t.json.tmp" "$out/ring_kernel_${thr}t.json"
  echo "ring kernel ${thr}t: $(cat "$out/ring_kernel_${thr}t.json")"
done

# ---- the sheet's sparse Cholesky: own against CHOLMOD (src/sparse_chol*.c) ----
# sheet_chol.jsonl  one line per sheet: factor + solve of the same Newton
#                   matrix, best of 3, interleaved (bench/bench_sheet_chol.c;
#                   both are serial: CHOLMOD runs its BLAS on one thread)
"$build/bench/bench_sheet_chol" 3 sheet_g2i sheet_r2 sheet_r2f sheet_g4i > "$out/sheet_chol.jsonl.tmp"
mv "$out/sheet_chol.jsonl.tmp" "$out/sheet_chol.jsonl"
echo "sheet Cholesky: $(cat "$out/sheet_chol.jsonl")"

# ---- time per step of the dynamics (src/step.c), with its breakdown ----
DROPSHEET=./bin/dropsheet sh bench/bench_step.sh

# ---- one whole default scene (make run), wall time ----
hyperfine --runs 1 --export-json "$out/make_run_default.json" \
  "./bin/dropsheet run --protocol clamped --theta-eq 90 --thickness 0.02 --mesh coarse --quiet --out results/run" > /dev/null
echo "default scene: $(sed -n 's/.*"mean": *\([0-9.]*\).*/\1/p' "$out/make_run_default.json" | head -1) s"
BUILD="$build" sh bench/run_bench_lu.sh ./bin/dropsheet   # dense LU -> results/bench/lu_summary.md
sh bench/summarize.sh

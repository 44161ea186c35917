#!/bin/sh
# Time per step of the enhanced-system dynamics (issue: droplet on a rigid
# substrate): hyperfine over whole `dropsheet bench` runs, and the breakdown
# (assembly, factorisation, rest; dgetrf, own LU, mixed solve of the step's
# own K and dgemm at its order, timed in the same process) that each run
# prints as JSON.  Results in results/bench/step_<protocol>_<mesh>_<T>t.json.
set -eu
bin=${DROPSHEET:-./bin/dropsheet}
out=results/bench
mkdir -p "$out"
for proto in rigid clamped; do
  for mesh in coarse fine; do
    steps=10; [ $mesh = fine ] && steps=3
    for thr in 1 2; do
      tag="${proto}_${mesh}_${thr}t"
      OMP_NUM_THREADS=$thr "$bin" bench --model 3d --protocol $proto --mesh $mesh --steps $steps \
        --threads $thr > "$out/step_$tag.json.tmp"
      mv "$out/step_$tag.json.tmp" "$out/step_$tag.json"
      hyperfine --warmup 1 --runs 3 --export-json "$out/hyperfine_step_$tag.json" \
        "OMP_NUM_THREADS=$thr $bin bench --model 3d --protocol $proto --mesh $mesh --steps $steps --threads $thr" \
        > /dev/null
      echo "step $tag: $(cat "$out/step_$tag.json")"
    done
  done
done

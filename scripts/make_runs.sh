#!/bin/sh
# Write the runs files of the figure studies (make runs-files):
#   results/<study>/runs.txt        coarse meshes (make figures)
#   results/<study>/runs_paper.txt  the paper's meshes (make figures-paper)
# One line of `dropsheet run` arguments per run, --out included; run them with
# scripts/sweep.sh (here) or scripts/slurm/sweep.sbatch (a cluster).  Every
# run has an explicit cap, --t-end 5 (tau0; uniaxial 6: the free lateral
# edges settle last), and stops earlier at equilibrium; the figures check
# `converged` and that the stretching had finished.
set -eu
T_END=5
for set in coarse paper; do
  mesh=coarse; f=runs.txt; tag=coarse
  [ $set = paper ] && { mesh=fine; f=runs_paper.txt; tag=paper; }
  common="--mesh $mesh --t-end $T_END"

  mkdir -p results/clamped    # figs 3 and 4: d x theta_eq, clamped edges
  {
    echo "# clamped sheet, d x theta_eq (figs 3, 4), $mesh meshes"
    for th in 60 90 120; do for d in 0.01 0.015 0.02 0.03 0.045; do
      echo "--protocol clamped --thickness $d --theta-eq $th $common --out results/clamped/${tag}_d${d}_th${th}"
    done; done
  } > results/clamped/$f

  mkdir -p results/micro      # fig 5: theta_micro vs theta_eq at d = 0.02
  {
    echo "# theta_micro against theta_eq, d = 0.02, clamped (fig 5), $mesh meshes"
    for th in 30 45 60 75 90 105 120 135 150; do
      # 150 deg: the 90 deg start cap folds over (a triangle inverts) at the automatic step
      dt=""; [ $th = 150 ] && dt=" --dt 0.001"
      echo "--protocol clamped --thickness 0.02 --theta-eq $th $common$dt --out results/micro/${tag}_th${th}"
    done
  } > results/micro/$f

  mkdir -p results/isotropic  # figs 6, 7: isotropic stretch, d = 0.02, 90 deg
  {
    echo "# isotropic stretch, d = 0.02, theta_eq = 90 (figs 6, 7), $mesh meshes"
    for e in 0 0.01 0.02 0.05 0.1 0.15 0.2 0.3; do
      echo "--protocol isotropic --strain $e --thickness 0.02 --theta-eq 90 $common --out results/isotropic/${tag}_e${e}"
    done
  } > results/isotropic/$f

  mkdir -p results/uniaxial   # figs 8, 9: uniaxial stretch, three lateral conditions
  {
    echo "# uniaxial stretch along x, d = 0.02, theta_eq = 90 (figs 8, 9), $mesh meshes"
    echo "# grips clamped (x-edges held in y) for every e; sliding grips (x-edges free in y)"
    echo "# at e = 0.15 for all three and at every e for free lateral edges"
    u="--protocol uniaxial --thickness 0.02 --theta-eq 90 --mesh $mesh --t-end 6" # slower to settle
    for lat in clamped controlled free; do
      for e in 0.15 0.1 0.05 0 0.125 0.075 0.025; do
        echo "$u --lateral $lat --strain $e --grips clamped --out results/uniaxial/${tag}_${lat}_e${e}"
      done
      echo "$u --lateral $lat --strain 0.15 --grips sliding --out results/uniaxial/${tag}_${lat}_e0.15_sliding"
    done
    for e in 0.1 0.05 0 0.125 0.075 0.025; do # free lateral edges: both grips at every e
      echo "$u --lateral free --strain $e --grips sliding --out results/uniaxial/${tag}_free_e${e}_sliding"
    done
  } > results/uniaxial/$f
done

#!/bin/sh
# A study's runs.txt as a Slurm job array, one run per task, the same file
# and the same skip rule as scripts/sweep.sh on a workstation:
#
#   n=$(sh scripts/sweep.sh --count results/uniaxial/runs.txt)
#   sbatch --array=1-$n scripts/slurm/sweep.sbatch results/uniaxial/runs.txt
#
# Submit from the repository root after `make bin/dropsheet` (the tasks use
# ./bin/dropsheet); then `make figN` on the login node plots the results.
#SBATCH --job-name=dropsheet-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=slurm-%A_%a.out
set -eu
cd "${SLURM_SUBMIT_DIR:-.}"
export THREADS="${SLURM_CPUS_PER_TASK:-1}"
exec sh scripts/sweep.sh --line "${SLURM_ARRAY_TASK_ID:?run as an array job}" "$1"

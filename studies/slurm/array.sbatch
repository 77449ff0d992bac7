#!/usr/bin/env bash
# One Slurm array for a whole study: each task runs a deterministic slice (shard) of the runs,
# chosen by `pdstudy run` from SLURM_ARRAY_TASK_ID/MIN/COUNT; finished runs are stored at once,
# so a requeued or resubmitted task skips them. Merge with `pdstudy collect` afterwards.
#
#   sbatch --array=0-7 studies/slurm/array.sbatch studies/paper-plate.toml
#   pdstudy collect results/paper-plate
#
#SBATCH --job-name=pdstudy
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=pdstudy-%A_%a.log
set -euo pipefail
study=${1:?usage: sbatch --array=0-N array.sbatch STUDY.toml}
bin=${PDSTUDY_BIN:-pdstudy}
exec "$bin" --threads "${SLURM_CPUS_PER_TASK:-1}" run "$study"

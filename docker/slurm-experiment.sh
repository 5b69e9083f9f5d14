#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# The 500-pile experiment as a Slurm job array: task K runs shard K of 8 into results/shard-K.
#   jobid=$(sbatch --parsable docker/slurm-experiment.sh)
#   sbatch --dependency=afterok:$jobid --wrap 'adom experiment merge results/shard-* --out results/merged'
# A requeued or resubmitted task resumes: finished piles are kept.
#SBATCH --job-name=adom-experiment
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=04:00:00
#SBATCH --output=results/slurm-%A_%a.log
set -euo pipefail
shards=8
exec adom experiment --piles 500 --seed 2013 --shard "${SLURM_ARRAY_TASK_ID}/${shards}" \
  --threads "${SLURM_CPUS_PER_TASK:-2}" --out "results/shard-${SLURM_ARRAY_TASK_ID}"

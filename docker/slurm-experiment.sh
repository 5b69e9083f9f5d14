#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# The 500-pile experiment as a Slurm job array: task K runs shard K of the array's tasks (8 by
# default) into results/shard-K.
#   jobid=$(sbatch --parsable docker/slurm-experiment.sh)
#   sbatch --dependency=afterok:$jobid --wrap 'adom experiment merge results/shard-* --out results/merged'
# A requeued or resubmitted task resumes: finished piles are kept. The environment may change
# the run (scripts/test-slurm does): ADOM (the binary), ADOM_PILES, ADOM_SEED, ADOM_RESULTS and
# ADOM_EXPERIMENT_ARGS (more flags, e.g. --engine mujoco --no-timing).
#SBATCH --job-name=adom-experiment
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=04:00:00
#SBATCH --output=results/slurm-%A_%a.log
set -euo pipefail
shards=${SLURM_ARRAY_TASK_COUNT:-8}
read -ra more <<<"${ADOM_EXPERIMENT_ARGS:-}"
exec "${ADOM:-adom}" experiment --piles "${ADOM_PILES:-500}" --seed "${ADOM_SEED:-2013}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${shards}" --threads "${SLURM_CPUS_PER_TASK:-2}" \
  --out "${ADOM_RESULTS:-results}/shard-${SLURM_ARRAY_TASK_ID}" "${more[@]}"

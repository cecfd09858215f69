#!/usr/bin/env bash
# Slurm job array: one shard of a hoist load sweep per array task, then merge.
#
#   sbatch --array=0-15 studies/cluster/slurm-sweep.sh studies/p16-reproduction.toml
#   # after all array tasks finished (e.g. sbatch --dependency=afterok:<jobid>):
#   hoist merge studies/p16-reproduction.toml shards/ --out reports/p16-reproduction
#
# Every shard writes shards/load_sweep.shard-I-of-N.jsonl; a shard that is
# killed and resubmitted continues where it stopped.
#SBATCH --job-name=hoist-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
set -euo pipefail
study="${1:?usage: slurm-sweep.sh STUDY}"
hoist -q sweep "$study" \
  --shard "$SLURM_ARRAY_TASK_ID" --of "$SLURM_ARRAY_TASK_COUNT" \
  --threads "${SLURM_CPUS_PER_TASK:-2}" --out shards

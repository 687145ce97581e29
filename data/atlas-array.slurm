#!/bin/bash
# An atlas as a Slurm job array: N shards, each an independent job that can
# be preempted and resumed, merged at the end.
#
#   sbatch data/atlas-array.slurm                       # the array
#   sbatch --dependency=afterok:<jobid> --wrap \
#     "build/bin/atlas merge out/shards/* --out out/atlas"   # then the merge
#
# A shard that receives SIGTERM (--signal below, or preemption) finishes the
# tiles in flight, writes them and exits with 75; --requeue makes Slurm run it
# again, and --resume picks up its verified tiles.
#SBATCH --job-name=atlas
#SBATCH --array=1-16
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120
#SBATCH --requeue
#SBATCH --output=out/logs/atlas-%A_%a.log

set -euo pipefail
CONFIG=${CONFIG:-data/publication.toml}
SHARDS=${SLURM_ARRAY_TASK_COUNT:-16}
K=${SLURM_ARRAY_TASK_ID}

export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK}
mkdir -p out/shards out/logs

# exec: the signal goes to atlas itself, not to this shell.
exec build/bin/atlas run "$CONFIG" --shard "$K/$SHARDS" --out "out/shards/$K" \
  --threads "$OMP_NUM_THREADS" --resume

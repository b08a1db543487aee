#!/usr/bin/env bash
# fls3d label on a Slurm cluster: one job-array task per shard (--shard i/N).
#
#   jid=$(sbatch --parsable --array=0-15 scripts/label_slurm.sh SEQ OUT)
#   sbatch --dependency=afterany:$jid --wrap \
#     "fls3d label --merge $(echo OUT/shard_{0..15} | tr ' ' ,) --output OUT"
#
# Task i of the array labels shard i/N of SEQ into OUT/shard_i with one
# worker per allocated CPU: the array index is the shard index, and N is the
# array's size when the array is 0..N-1. To resubmit some tasks of an N-shard
# run, give N explicitly (sbatch exports the environment):
#   FLS3D_SHARDS=16 sbatch --array=3,7 scripts/label_slurm.sh SEQ OUT
# Tasks are resumable: a requeued or re-submitted task skips the frames it
# finished (`fls3d label` refuses a folder of another sequence).
# A task exits 1 when a frame failed (listed in its manifest), so the merge
# depends on afterany, and reports the failures itself.
# Set FLS3D to the binary when `fls3d` is not on PATH. The #SBATCH lines
# below are defaults; sbatch's command-line options override them.
#SBATCH --job-name=fls3d-label
#SBATCH --cpus-per-task=8
#SBATCH --mem-per-cpu=400M
#SBATCH --time=08:00:00
#SBATCH --requeue
#SBATCH --output=fls3d-label-%A_%a.log
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-<N-1> $0 SEQ OUT [more fls3d label flags]" >&2
  exit 2
fi
SEQ=$1
OUT=$2
shift 2
: "${SLURM_ARRAY_TASK_ID:?not a Slurm array task (submit with sbatch --array)}"
SHARD=$SLURM_ARRAY_TASK_ID
if [ -n "${FLS3D_SHARDS:-}" ]; then
  COUNT=$FLS3D_SHARDS
else
  : "${SLURM_ARRAY_TASK_COUNT:?not a Slurm array task}"
  COUNT=$SLURM_ARRAY_TASK_COUNT
  MIN=${SLURM_ARRAY_TASK_MIN:-0}
  MAX=${SLURM_ARRAY_TASK_MAX:-$((COUNT - 1))}
  # A partial array (a resubmission of some tasks) or one with gaps does not
  # say how many shards there are: guessing would relabel into wrong shards.
  if [ "$MIN" -ne 0 ] || [ "$MAX" -ne $((COUNT - 1)) ]; then
    echo "label_slurm.sh: the array is ${MIN}-${MAX} with $COUNT tasks, not" \
      "0-$((COUNT - 1)); set FLS3D_SHARDS to the number of shards (e.g." \
      "FLS3D_SHARDS=16 sbatch --array=3,7 ...)" >&2
    exit 2
  fi
fi
FLS3D=${FLS3D:-fls3d}

exec "$FLS3D" label --dataset "$SEQ" --output "$OUT/shard_$SHARD" \
  --shard "$SHARD/$COUNT" --threads "${SLURM_CPUS_PER_TASK:-0}" "$@"

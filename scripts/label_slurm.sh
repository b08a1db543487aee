#!/usr/bin/env bash
# fls3d label on a Slurm cluster: one job-array task per shard (--shard i/N).
#
#   jid=$(sbatch --parsable --array=0-15 scripts/label_slurm.sh SEQ OUT)
#   sbatch --dependency=afterany:$jid --wrap \
#     "fls3d label --merge $(echo OUT/shard_{0..15} | tr ' ' ,) --output OUT"
#
# Task i of N labels shard i/N of SEQ into OUT/shard_i with one worker per
# allocated CPU. The array must be contiguous (0-15, not 0-15:2). Tasks are
# resumable: a requeued or re-submitted task skips the frames it finished.
# A task exits 1 when a frame failed (listed in its manifest), so the merge
# depends on afterany, and reports the failures itself.
# Set FLS3D to the binary when `fls3d` is not on PATH.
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
: "${SLURM_ARRAY_TASK_COUNT:?not a Slurm array task}"
MIN=${SLURM_ARRAY_TASK_MIN:-0}
SHARD=$((SLURM_ARRAY_TASK_ID - MIN))
COUNT=$SLURM_ARRAY_TASK_COUNT
FLS3D=${FLS3D:-fls3d}

exec "$FLS3D" label --dataset "$SEQ" --output "$OUT/shard_$SHARD" \
  --shard "$SHARD/$COUNT" --threads "${SLURM_CPUS_PER_TASK:-0}" "$@"

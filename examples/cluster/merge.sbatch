#!/bin/bash
# The job after a study's array (validate-array.sbatch): `seatdyn merge` over $STUDY/shard-*/ into
# $STUDY/merged. Submit it with --dependency=afterok:<array job id>; if a task fails, Slurm cancels this
# job (--kill-on-invalid-dep) instead of leaving it pending: re-run that task, then submit the merge again.
# Merge refuses a missing, cut-short, duplicated or foreign shard and names the task to re-run.
#
#SBATCH --job-name=seatdyn-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --kill-on-invalid-dep=yes
#SBATCH --output=%x-%j.out
set -euo pipefail

SEATDYN=${SEATDYN:-seatdyn}
STUDY=${STUDY:-${SLURM_SUBMIT_DIR:-$PWD}/seatdyn-study}

shopt -s nullglob
shards=("$STUDY"/shard-*/)
if [ "${#shards[@]}" -eq 0 ]; then
  echo "merge.sbatch: no $STUDY/shard-K directories: did the array run with this STUDY?" >&2
  exit 2
fi
exec "$SEATDYN" merge "${shards[@]}" -o "$STUDY/merged"

#!/bin/bash
# A Monte Carlo validation study (docs/batches.md) as a Slurm job array; docs/cluster.md explains it.
#
# Task K of N runs `seatdyn validate … --shard K/N` and writes its shard into $STUDY/shard-K; a dependent
# job (merge.sbatch) runs `seatdyn merge` over the N shards into $STUDY/merged, which is byte for byte the
# study run on one machine. From the directory the posture paths are relative to (the repository here):
#
#   export STUDY=$PWD/mc-study SHARDS=16        # both jobs read these: sbatch passes the environment on
#   jid=$(sbatch --parsable --array=1-$SHARDS examples/cluster/validate-array.sbatch)
#   sbatch --dependency=afterok:$jid examples/cluster/merge.sbatch
#
# A failed task K is re-run alone (it replaces only its own shard's files), then the merge again:
#
#   jid=$(sbatch --parsable --array=K examples/cluster/validate-array.sbatch)
#   sbatch --dependency=afterok:$jid examples/cluster/merge.sbatch
#
#SBATCH --job-name=seatdyn-validate
#SBATCH --array=1-16
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail

# The study. Edit it here or override it from the environment at submission; every task of one study,
# and a re-run, must see the same values (merge refuses a shard of another study).
SEATDYN=${SEATDYN:-seatdyn}                                   # the binary (on PATH, or a path)
STUDY=${STUDY:-${SLURM_SUBMIT_DIR:-$PWD}/seatdyn-study}       # shard-K/ and merged/ go here
SHARDS=${SHARDS:-16}                                          # N: the array is 1-N
VARIANTS=${VARIANTS:-100000}
SEED=${SEED:-1}
POSTURES=${POSTURES:-postures/normal-no-backrest.yaml}        # space-separated, relative to the submit dir
VARY=${VARY:-joints.*=±20 couplings.*=±20}                    # space-separated PATH=±PCT

K=${SLURM_ARRAY_TASK_ID:-}
if [ -z "$K" ]; then
  echo "validate-array.sbatch: not a job array task; submit it with sbatch --array=1-$SHARDS" >&2
  exit 2
fi
if [ "$K" -lt 1 ] || [ "$K" -gt "$SHARDS" ]; then
  echo "validate-array.sbatch: task $K is outside 1..$SHARDS: submit --array=1-N with SHARDS=N" >&2
  exit 2
fi
read -r -a postures <<<"$POSTURES"   # read -a: no glob expansion of `joints.*`
read -r -a vary_args <<<"$VARY"
vary=()
for v in "${vary_args[@]}"; do vary+=(--vary "$v"); done

echo "task $K of $SHARDS on $(hostname) with ${SLURM_CPUS_PER_TASK:-1} CPUs -> $STUDY/shard-$K"
exec "$SEATDYN" validate "${postures[@]}" --variants "$VARIANTS" "${vary[@]}" --seed "$SEED" \
  --shard "$K/$SHARDS" --threads "${SLURM_CPUS_PER_TASK:-1}" --report "$STUDY/shard-$K"

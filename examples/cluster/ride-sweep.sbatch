#!/bin/bash
# TEMPLATE, NOT RUN BY CI: `seatdyn ride` does not exist yet (another issue adds it), so this file is the
# shape of a ride sweep on a job array, written against the interface DESIGN.md gives for `seatdyn ride`
# (`ride ASSEMBLY.yaml --road iso8608:C --speed V [--spectral] [-o out.csv]`) and nothing more. It refuses
# to run until `seatdyn ride` exists. When ride sweeps get `--shard K/N` and a merge, replace the cell loop
# below by one `seatdyn ride … --road … --speed … --shard K/N --threads … --report $STUDY/shard-K`, as in
# validate-array.sbatch, and the gathering step by merge.sbatch (docs/cluster.md).
#
# Each task K computes the cells (road class, speed) with index i mod N = K - 1 of the grid
# ROADS × SPEEDS, one `seatdyn ride` per cell, into $STUDY/shard-K/<class>-<speed>.csv.
#
#   export STUDY=$PWD/ride-study SHARDS=8 ASSEMBLY=postures/vehicles/…yaml
#   sbatch --array=1-$SHARDS examples/cluster/ride-sweep.sbatch
#
#SBATCH --job-name=seatdyn-ride
#SBATCH --array=1-8
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail

SEATDYN=${SEATDYN:-seatdyn}
STUDY=${STUDY:-${SLURM_SUBMIT_DIR:-$PWD}/seatdyn-ride-study}
SHARDS=${SHARDS:-8}
ASSEMBLY=${ASSEMBLY:?set ASSEMBLY to the occupant-in-vehicle file to ride}
ROADS=${ROADS:-A B C D E}                     # ISO 8608 road classes
SPEEDS=${SPEEDS:-10 15 20 25 30 35 40}        # m/s

if ! "$SEATDYN" ride --help >/dev/null 2>&1; then
  echo "ride-sweep.sbatch: this seatdyn has no \`ride\` command yet; this template waits for it" >&2
  exit 2
fi
K=${SLURM_ARRAY_TASK_ID:?"submit with sbatch --array=1-$SHARDS"}
if [ "$K" -lt 1 ] || [ "$K" -gt "$SHARDS" ]; then
  echo "ride-sweep.sbatch: task $K is outside 1..$SHARDS: submit --array=1-N with SHARDS=N" >&2
  exit 2
fi

out=$STUDY/shard-$K
mkdir -p "$out"
i=0
for road in $ROADS; do
  for speed in $SPEEDS; do
    if [ $((i % SHARDS)) -eq $((K - 1)) ]; then
      # Written under a temporary name and renamed: a re-run task replaces only its own, whole files.
      "$SEATDYN" ride "$ASSEMBLY" --road "iso8608:$road" --speed "$speed" --spectral \
        -o "$out/.$road-$speed.csv.tmp"
      mv "$out/.$road-$speed.csv.tmp" "$out/$road-$speed.csv"
    fi
    i=$((i + 1))
  done
done

#!/usr/bin/env bash
# Writes every shipped posture's and vehicle's outputs (frf, modes, simulate, ride --spectral and --duration,
# validate with its report) into OUT, so that a refactoring can be checked cell by cell against the outputs
# before it: `tests/outputs/snapshot.sh BIN before/`, change, rebuild, `... BIN after/`, then
# `python3 tests/outputs/compare.py before after` (1e-9 relative on spectra and tables, 1e-6 on time histories).
set -uo pipefail
BIN=${1:?usage: snapshot.sh SEATDYN_BINARY OUT_DIR}
OUT=${2:?usage: snapshot.sh SEATDYN_BINARY OUT_DIR}
mkdir -p "$OUT"
cd "$(dirname "$0")/../.."
run() { local name=$1; shift; "$BIN" "$@" >"$OUT/$name.stdout" 2>"$OUT/$name.stderr"; echo $? >"$OUT/$name.rc"; }
for p in postures/*.yaml postures/published/*.yaml; do
  n=$(basename "$p" .yaml)
  run "frf-$n" frf "$p" --freq-log 0.5:30:60 -o "$OUT/frf-$n.csv"
  run "modes-$n" modes "$p" -o "$OUT/modes-$n.csv"
  run "check-$n" check "$p" --json
  run "sim-$n" simulate "$p" --excitation 'seat:z=sine(freq=4,accel=1)' --duration 2 -o "$OUT/sim-$n.csv"
done
for p in postures/vehicles/*.yaml; do
  n=$(basename "$p" .yaml)
  run "frf-$n" frf "$p" --freq-log 0.5:30:60 -o "$OUT/frf-$n.csv"
  run "modes-$n" modes "$p" -o "$OUT/modes-$n.csv"
  run "ride-spectral-$n" ride "$p" --road iso8608:C --speed 20 --spectral --json "$OUT/ride-spectral-$n.json" -o "$OUT/ride-spectral-$n.csv"
  run "ride-time-$n" ride "$p" --road iso8608:C --speed 20 --duration 5 --seed 1 --json "$OUT/ride-time-$n.json" -o "$OUT/ride-time-$n.csv"
done
run validate validate --dataset data/biodynamics/curves --report "$OUT/validation-report"
# ISO 2631-1 evaluation of every simulated record: the first sensor's three directions and the second's z
# with every weighting, a SEAT of the two, and the one-third-octave bands.
for f in "$OUT"/sim-*.csv; do
  n=$(basename "$f" .csv)
  mapfile -t a < <(head -1 "$f" | tr ',' '\n' | grep '^a_')
  [ "${#a[@]}" -ge 6 ] || continue
  run "exposure-$n" exposure "$f" --signal "${a[0]}:Wd" --signal "${a[1]}:Wk" --signal "${a[2]}:We" \
    --signal "${a[1]}:Wc" --signal "${a[4]}:Wj" --signal "${a[4]}:Wf" --signal "${a[4]}:Wb" \
    --seat "${a[1]}/${a[4]}" --json "$OUT/exposure-$n.json" --third-octave "$OUT/exposure-$n-bands.csv"
done

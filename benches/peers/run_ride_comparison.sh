#!/usr/bin/env bash
# seatdyn's spectral ride of the shipped assembly (benches/ride.rs, ride_spectral on
# half-car-normal-backrest-20) against
# numpy + scipy.signal (benches/peers/ride_scipy.py) on the same matrices, in one run, both pinned to one
# core (taskset -c 0), OpenBLAS single-threaded. Prints the times, the ratio and how far the two results
# are apart; docs/performance.md records the numbers. Usage: bash benches/peers/run_ride_comparison.sh
set -euo pipefail
cd "$(dirname "$0")/../.."

# One core for both sides (taskset), or unpinned where there is no taskset.
on_one_core() {
    if command -v taskset >/dev/null 2>&1; then taskset -c 0 "$@"; else "$@"; fi
}
tmp_dir=$(mktemp -d)
trap 'rm -rf "$tmp_dir"' EXIT
python3 -c 'import numpy, scipy' 2>/dev/null || python3 -m pip install --quiet numpy scipy

# Build on both cores first, then time pinned to one.
cargo bench --bench ride --no-run
SEATDYN_DUMP=1 on_one_core cargo bench --bench ride -- ride_spectral --color never \
    | tee "$tmp_dir/seatdyn.txt"

# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE (set on some machines for old OpenBLAS builds) slow a current numpy.
on_one_core env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 \
    python3 benches/peers/ride_scipy.py > "$tmp_dir/scipy.json"

python3 - "$tmp_dir/seatdyn.txt" "$tmp_dir/scipy.json" <<'PY'
import json, re, sys

UNITS = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}

def sec(t):
    v, u = t.split()
    return float(v) * UNITS[u]

fast = med = None
for line in open(sys.argv[1], encoding="utf-8"):
    if "half-car-normal-backrest-20" in line:
        cells = [c.strip() for c in line.split("half-car-normal-backrest-20", 1)[1].split("│")]
        fast, med = sec(cells[0]), sec(cells[2])
py = json.load(open(sys.argv[2]))
print()
print(f"spectral ride, half car + 14-DoF occupant ({py['ndof']} DoF), {py['points']} frequencies, "
      f"{py['rows']} sensor directions, class C at 20 m/s")
print(f"  seatdyn      fastest {fast * 1e3:.3f} ms, median {med * 1e3:.3f} ms (target <= 5 ms)")
print(f"  numpy+scipy  best    {py['best_s'] * 1e3:.3f} ms, median {py['median_s'] * 1e3:.3f} ms "
      f"(numpy {py['numpy']}, scipy {py['scipy']})")
print(f"  ratio scipy/seatdyn: {py['best_s'] / fast:.1f}x (fastest), {py['median_s'] / med:.1f}x (median)")
print(f"  results: r.m.s. within {py['max_rel_diff_rms']:.1e}, a_w within {py['max_rel_diff_a_w']:.1e} "
      f"(worst {py['worst_a_w']}); SEAT {py['seat_seatdyn']:.10f} vs {py['seat_scipy']:.10f}")
PY

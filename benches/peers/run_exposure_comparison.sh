#!/usr/bin/env bash
# Runs the seatdyn benchmark (benches/exposure.rs) and its scipy peer (exposure_scipy.py) on the same
# 1 kHz, 3-axis, 1-hour in-memory record, one after the other, and prints the ratio scipy / seatdyn.
# Needs: python3 with numpy and scipy (pip install numpy scipy).
set -euo pipefail
cd "$(dirname "$0")/../.."
rust_out=$(cargo bench --bench exposure 2>/dev/null | tee /dev/stderr)
# divan prints: name | fastest | slowest | median | mean | samples | iters; take the median column.
rust_median=$(echo "$rust_out" | grep weighting_and_metrics_1h | awk -F'│' '{print $3}' | xargs)
py_out=$(python3 benches/peers/exposure_scipy.py data/iso8041/parameters.csv)
echo "scipy: $py_out"
python3 - "$rust_median" "$py_out" <<'PY'
import json, re, sys
value, unit = re.match(r"([\d.]+)\s*(\w+)", sys.argv[1]).groups()
rust_s = float(value) * {"s": 1, "ms": 1e-3, "µs": 1e-6, "us": 1e-6}[unit]
py_s = json.loads(sys.argv[2])["median_s"]
print(f"seatdyn {rust_s:.3f} s, scipy {py_s:.3f} s: scipy/seatdyn = {py_s / rust_s:.2f}x")
PY

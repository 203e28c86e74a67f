#!/usr/bin/env bash
# seatdyn's generalised-α integrator vs MuJoCo (implicitfast) on the same models, same excitation, one core.
# Exports the MJCF (`seatdyn export --mjcf`), takes the reference amplitude from seatdyn's linear FRF
# (`seatdyn frf --freqs 4 --input seat:z`, |T_head_z|), runs benches/integrator.rs (SEATDYN_INTEGRATOR_REPORT)
# and benches/peers/mujoco_compare.py pinned to core 0, and prints the table for docs/performance.md.
# Needs: cargo, python3 with numpy and mujoco (`pip install mujoco`), taskset.
set -euo pipefail
cd "$(dirname "$0")/../.."
FREQ=4
OUT=${CARGO_TARGET_DIR:-target}/mujoco-comparison
mkdir -p "$OUT"
cargo build --release --quiet
cargo bench --bench integrator --no-run --quiet 2>/dev/null || cargo bench --bench integrator --no-run
# Private copies: the target directory may be shared with other builds.
cp "${CARGO_TARGET_DIR:-target}/release/seatdyn" "$OUT/seatdyn"
cp "$(ls -t ${CARGO_TARGET_DIR:-target}/release/deps/integrator-* | grep -v '\.d$' | head -1)" "$OUT/integrator-bench"
BIN=$OUT/seatdyn
BENCH=$OUT/integrator-bench
: > "$OUT/results.jsonl"
for spec in chain14:benches/data/chain14.yaml upright:postures/example-upright.yaml; do
  label=${spec%%:*}; posture=${spec#*:}
  "$BIN" export "$posture" --mjcf "$OUT/$label.xml"
  ref=$("$BIN" frf "$posture" --freqs $FREQ --input seat:z | awk -F, '$3=="T_head_z"{print $4}')
  echo "{\"engine\": \"frf\", \"model\": \"$label\", \"amplitude\": $ref}" >> "$OUT/results.jsonl"
  taskset -c 0 python3 benches/peers/mujoco_compare.py "$OUT/$label.xml" "$label" --freq $FREQ >> "$OUT/results.jsonl"
done
SEATDYN_INTEGRATOR_REPORT=1 taskset -c 0 "$BENCH" --bench 2>/dev/null | grep '^{' >> "$OUT/results.jsonl"
python3 - "$OUT/results.jsonl" <<'PY'
import json, sys, math
rows = [json.loads(l) for l in open(sys.argv[1])]
ref = {r["model"]: r["amplitude"] for r in rows if r["engine"] == "frf"}
print(f"| model | engine | dt (ms) | steps/s | raw mj_step/s | sim s per wall s | head-z amplitude error |")
print("|---|---|---|---|---|---|---|")
for r in rows:
    if r["engine"] == "frf":
        continue
    r["err"] = abs(r["amplitude"] / ref[r["model"]] - 1)
    rate = r.get("raw_steps_per_s", r["steps_per_s"])
    r["speed"] = rate * r["dt"]
    raw = f'{r["raw_steps_per_s"]:.0f}' if "raw_steps_per_s" in r else "–"
    print(f'| {r["model"]} | {r["engine"]} | {r["dt"]*1e3:g} | {r["steps_per_s"]:.0f} | {raw} | {r["speed"]:.0f} | {r["err"]:.2e} |')
print()
for model in ref:
    s = {r["dt"]: r for r in rows if r["model"] == model and r["engine"] == "seatdyn"}
    m = {r["dt"]: r for r in rows if r["model"] == model and r["engine"] == "mujoco"}
    for dt in (1e-3, 5e-4):
        if dt in s and dt in m:
            print(f'{model}: equal dt = {dt*1e3:g} ms: seatdyn / MuJoCo throughput = {s[dt]["steps_per_s"]/m[dt]["raw_steps_per_s"]:.2f} '
                  f'(vs MuJoCo with the Python driver: {s[dt]["steps_per_s"]/m[dt]["steps_per_s"]:.2f})')
    # Equal accuracy: the cheapest MuJoCo run at least as accurate as seatdyn's at dt = 1 ms, else the best MuJoCo
    # run against the cheapest seatdyn run at least as accurate as it.
    target = s[1e-3]["err"]
    ok = [r for r in m.values() if r["err"] <= target]
    if ok:
        best = max(ok, key=lambda r: r["speed"])
        print(f'{model}: equal accuracy (error <= {target:.1e}): seatdyn dt 1 ms vs MuJoCo dt {best["dt"]*1e3:g} ms: '
              f'{s[1e-3]["speed"]/best["speed"]:.2f}x')
    else:
        mb = min(m.values(), key=lambda r: r["err"])
        sok = [r for r in s.values() if r["err"] <= mb["err"]]
        sb = max(sok, key=lambda r: r["speed"])
        print(f'{model}: no MuJoCo run reaches seatdyn\'s dt = 1 ms error {target:.1e}; MuJoCo\'s best is {mb["err"]:.1e} '
              f'(dt {mb["dt"]*1e3:g} ms); seatdyn reaches it at dt {sb["dt"]*1e3:g} ms: equal-accuracy ratio >= '
              f'{sb["speed"]/mb["speed"]:.1f}x')
PY

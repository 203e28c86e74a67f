#!/usr/bin/env python3
"""Prints the README's status tables from a `seatdyn validate --report DIR` run (results.json, curves.json).

    target/release/seatdyn validate --dataset data/biodynamics/curves --report target/validation-report
    python3 models/tools/status_table.py target/validation-report
"""
import json
import sys

d = sys.argv[1] if len(sys.argv) > 1 else "target/validation-report"
rows = json.load(open(f"{d}/results.json"))
curves = json.load(open(f"{d}/curves.json"))
mark = lambda r: "" if r["passed"] else " ✗"
by = {}
for r in rows:
    by.setdefault(r["posture"], {})[r["id"]] = r
print("| posture | AM peak (Hz) | STHT peak (Hz) | AM(0.5 Hz) vs static load/g | no AM peak < 2 Hz (dip) | 1-DoF f0 (Hz) |")
print("|---|---|---|---|---|---|")
for p, c in sorted(by.items()):
    if p == "*" or "am_principal_resonance" not in c:
        continue
    s = c["static_apparent_mass"]
    pct = s["note"].split("difference ")[-1] if "difference" in s["note"] else "-"
    lo = c["no_low_frequency_am_peak"]
    f0 = c["am_normalised_1dof"]
    print(f"| `{p}` | {c['am_principal_resonance']['measured']:.2f}{mark(c['am_principal_resonance'])} "
          f"| {c['stht_principal_resonance']['measured']:.2f}{mark(c['stht_principal_resonance'])} "
          f"| {s['measured']:.1f} kg ({pct}){mark(s)} | {100 * lo['measured']:.1f} %{mark(lo)} "
          f"| {f0['measured']:.2f}{mark(f0)} |")
print()
for r in rows:
    if r["posture"] == "*" or r["id"] == "magnitude_softening":
        print(f"- `{r['id']}`: {r['measured']:+.2f}{mark(r)} ({r['note'][:160]})")
print()
print("| posture | dataset | fitted | rel. rms (mass-scaled) | within range | peak model / data (Hz) | peak magnitude error | acceptance |")
print("|---|---|---|---|---|---|---|---|")
for c in curves:
    m = c.get("metrics")
    if not m:
        continue
    s = (c.get("scaled") or {}).get("metrics") or {}
    rel = f"{m['relative_rms_error']:.3f}" + (f" ({s['relative_rms_error']:.3f})" if s else "")
    w = m.get("within_range_fraction")
    check = next((r for r in rows if r["id"] == c["id"] and r["posture"] == c["posture"]), None)
    acc = "informational" if check is None or check["target"].startswith("informational") or "judged for" in check["target"] and c["posture"] not in check["target"].split("judged for ")[1] else ("pass" if check["passed"] else "✗ fail")
    pm = m["peak_magnitude_error"] / m["data_peak_magnitude"] if m["data_peak_magnitude"] else float("nan")
    print(f"| `{c['posture']}` | {c['id'][6:]} | {'fitted' if c['fitted'] else 'held out'} | {rel} | "
          f"{'-' if w is None else f'{100 * w:.0f} %'} | {m['model_peak_hz']:.2f} / {m['data_peak_hz']:.2f} | "
          f"{100 * pm:+.1f} % | {acc} |")

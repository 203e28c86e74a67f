#!/usr/bin/env python3
"""Peer for benches/ride.rs: the spectral ride of the shipped assembly computed with numpy and scipy.signal
from the same matrices.

Reads target/bench-ride-assembly-linear.json (written by `SEATDYN_DUMP=1 cargo bench --bench ride`): the
linear model of postures/vehicles/half-car-normal-backrest-20.yaml (M, C, K, B_d, B_v, sensor rows), its
axles (input, lag behind the front axle), the ISO 8608 road (class C), the speed (20 m/s) and seatdyn's
r.m.s. and a_w of every responding sensor direction. Computes, on the same 2001 log-spaced frequencies,

    x_i = (K + jωC − ω²M)⁻¹ (B_d e_i u + B_v e_i u̇),  u = −1/ω², u̇ = 1/(jω)   (np.linalg.solve, batched)
    H   = Σ_i (−ω² S x_i) e^{−jω lag_i / v}                                     (every sensor row)
    G   = ω⁴ Gd(f/v)/v |H|²,  Gd(n) = Gd(n₀)(n/n₀)^−w in the band
    rms = (∫ G df)^½,  a_w = (∫ |W(f)|² G df)^½                                 (Simpson in ln f, scipy)

with |W| the ISO 2631-1 analytic weighting built from data/iso8041/parameters.csv and evaluated by
scipy.signal.freqs. Times the whole (timeit, best of several repeats) and compares with seatdyn. Prints
one JSON object on stdout.

Usage: ride_scipy.py [DUMP.json] [--repeat R] [--number N]
"""

import argparse
import csv
import json
import math
import timeit

import numpy as np
import scipy
import scipy.integrate
import scipy.signal

Q_BAND = 1.0 / math.sqrt(2.0)


def weighting_ba(row):
    """The analog weighting as (b, a) polynomials in s (rad/s): Hh·Hl·Ht·Hs of ISO 2631-1 Annex A."""
    w = lambda f: 2.0 * math.pi * float(f)
    b, a = np.array([1.0]), np.array([1.0])
    f1, f2 = float(row["f1_hz"]), float(row["f2_hz"])
    if math.isfinite(f1):
        w1 = w(f1)
        b, a = np.polymul(b, [1.0, 0.0, 0.0]), np.polymul(a, [1.0, w1 / Q_BAND, w1 * w1])
    if math.isfinite(f2):
        w2 = w(f2)
        b, a = np.polymul(b, [w2 * w2]), np.polymul(a, [1.0, w2 / Q_BAND, w2 * w2])
    k = float(row["K"] or 1.0)
    f3, f4 = float(row["f3_hz"]), float(row["f4_hz"])
    if math.isfinite(f4):
        w3, w4, q4 = w(f3), w(f4), float(row["Q4"])
        # Ht = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
        b = np.polymul(b, [k / w3, k])
        a = np.polymul(a, [1.0 / (w4 * w4), 1.0 / (q4 * w4), 1.0])
    f5, f6 = float(row["f5_hz"]), float(row["f6_hz"])
    if math.isfinite(f5):
        w5, w6, q5, q6 = w(f5), w(f6), float(row["Q5"]), float(row["Q6"])
        g = (w5 / w6) ** 2
        b = np.polymul(b, [g / (w5 * w5), g / (q5 * w5), g])
        a = np.polymul(a, [1.0 / (w6 * w6), 1.0 / (q6 * w6), 1.0])
    return b, a


def load(path):
    with open(path) as f:
        d = json.load(f)
    mats = {k: np.array(d[k], dtype=float) for k in ("m", "c", "k", "b_d", "b_v", "sensors")}
    return d, mats


def ride(d, mats, weights):
    """(rms, a_w) of every dumped sensor row."""
    v = d["speed_m_s"]
    lo, hi = d["road"]["band"][0] * v, d["road"]["band"][1] * v
    f = np.geomspace(lo, hi, d["points"])
    f[0], f[-1] = lo, hi
    om = 2.0 * math.pi * f
    z = mats["k"][None] + 1j * om[:, None, None] * mats["c"][None] - (om ** 2)[:, None, None] * mats["m"][None]
    inputs = [a["input"] for a in d["axles"]]
    u, ud = -1.0 / om ** 2, 1.0 / (1j * om)
    rhs = (mats["b_d"][:, inputs][None] * u[:, None, None] + mats["b_v"][:, inputs][None] * ud[:, None, None])
    x = np.linalg.solve(z, rhs)                                        # (nf, n, axles)
    delay = np.exp(-1j * om[:, None] * np.array([a["lag_m"] / v for a in d["axles"]])[None])  # (nf, axles)
    xs = np.einsum("fna,fa->fn", x, delay)                             # the axles' sum, delayed
    rows = [r["row"] for r in d["results"]]
    h = -(om ** 2)[:, None] * (xs @ mats["sensors"][rows].T)          # (nf, rows)
    road = d["road"]
    n = f / v
    gd = road["gd_n0"] * (n / road["n0"]) ** (-road["waviness"])
    psd = (om ** 4 * gd / v)[:, None] * np.abs(h) ** 2
    lnf = np.log(f)
    w2 = np.stack([weights[r["weighting"]](om) for r in d["results"]], axis=1)
    rms = np.sqrt(scipy.integrate.simpson(psd * f[:, None], x=lnf, axis=0))
    a_w = np.sqrt(scipy.integrate.simpson(psd * w2 * f[:, None], x=lnf, axis=0))
    return rms, a_w


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dump", nargs="?", default="target/bench-ride-assembly-linear.json")
    ap.add_argument("--parameters", default="data/iso8041/parameters.csv")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--number", type=int, default=5)
    args = ap.parse_args()
    d, mats = load(args.dump)
    with open(args.parameters, newline="") as fh:
        table = {r["weighting"]: weighting_ba(r) for r in csv.DictReader(fh)}
    weights = {name: (lambda om, ba=ba: np.abs(scipy.signal.freqs(ba[0], ba[1], worN=om)[1]) ** 2)
               for name, ba in table.items()}
    rms, a_w = ride(d, mats, weights)
    times = timeit.repeat(lambda: ride(d, mats, weights), repeat=args.repeat, number=args.number)
    per = sorted(t / args.number for t in times)
    ref_rms = np.array([r["rms"] for r in d["results"]])
    ref_aw = np.array([r["a_w"] for r in d["results"]])
    names = [f'{r["sensor"]}:{r["direction"]}' for r in d["results"]]
    pan = names.index("seat_pan:z") if "seat_pan:z" in names else None
    floor = names.index("floor:z") if "floor:z" in names else None
    print(json.dumps({
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "ndof": d["ndof"],
        "rows": len(names),
        "points": d["points"],
        "best_s": per[0],
        "median_s": per[len(per) // 2],
        "max_rel_diff_rms": float(np.max(np.abs(rms / ref_rms - 1.0))),
        "max_rel_diff_a_w": float(np.max(np.abs(a_w / ref_aw - 1.0))),
        "worst_a_w": names[int(np.argmax(np.abs(a_w / ref_aw - 1.0)))],
        "seat_scipy": float(a_w[pan] / a_w[floor]) if pan is not None and floor is not None else None,
        "seat_seatdyn": (d.get("seat") or {}).get("seat"),
    }))


if __name__ == "__main__":
    main()

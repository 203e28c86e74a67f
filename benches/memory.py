#!/usr/bin/env python3
"""Peak memory of long simulations (issue 12: constant memory for long runs).

Runs `seatdyn simulate` of the occupant (normal-backrest-20, 1 ms steps, CSV to /dev/null) for several
durations under two seat:z excitations, and prints the peak resident set size of each run (the child's
own getrusage, from wait4):

- `random`: random(band=0.5:20,rms=1,seed=3), computed as the run goes;
- `file`: a measured record of the same length sampled at 1 kHz (a 0.5-20 Hz multisine of 1 m/s² r.m.s. on a
  0.2 m/s² offset, written to a temporary CSV first: 28.8 million rows, 0.66 GB, for 8 h), read by
  file(path=...,column=a_z) in bounded memory.

Memory that stays flat as the duration grows is what streaming promises. The record is written by a child
process: ru_maxrss counts what a child had before it became seatdyn (a fork of this script), so the script
itself stays small (about 10 MB, below any run) and never loads numpy.

- `ride`: `seatdyn ride` of the half car (postures/vehicles/half-car.yaml) on ISO 8608 class C at 20 m/s, in
  the time domain (issue 19: a random road longer than one table is ridden as a whole number of periods of
  one road, so memory is bounded however long the ride).

    python3 benches/memory.py                   # 60 s, 600 s, 3600 s, both excitations
    python3 benches/memory.py 28800             # add 8 h (about 7 minutes a run on one free core)
    python3 benches/memory.py --only file 28800
    python3 benches/memory.py --only ride 28800   # the 8-hour ride (about 3 minutes on one free core)
    SEATDYN=path/to/seatdyn python3 benches/memory.py
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("SEATDYN", os.path.join(ROOT, "target", "release", "seatdyn"))
RATE_HZ = 1000
CHUNK_ROWS = 1 << 20


def write_record(path, duration_s):
    """A seat acceleration record of `duration_s` seconds at RATE_HZ: 40 tones of random phase over
    0.5-20 Hz, 1 m/s² r.m.s., on a 0.2 m/s² offset (the mean the reader removes). Each tone has a whole
    number of periods in the record, as the `random` kind's do in its period: the mean the reader
    removes is then the offset alone. (Tones off that grid leave a mean of order A/(ωT) behind, whose
    double integral, a parabola of ~1e-4·T²/2 in the displacement, the 1 s ramp's W''·D term turns into
    ±70 m/s² at T = 600 s: see docs/robustness.md.)"""
    import numpy as np

    rng = np.random.default_rng(7)
    freqs = np.round(np.geomspace(0.5, 20.0, 40) * duration_s) / duration_s
    phases = rng.uniform(0.0, 2.0 * np.pi, freqs.size)
    amp = np.sqrt(2.0 / freqs.size)
    rows = int(round(duration_s * RATE_HZ)) + 1
    with open(path, "w") as f:
        f.write("time_s,a_z\n")
        for start in range(0, rows, CHUNK_ROWS):
            i = np.arange(start, min(rows, start + CHUNK_ROWS))
            t = i / RATE_HZ
            a = 0.2 + amp * np.sin(2.0 * np.pi * np.outer(t, freqs) + phases).sum(axis=1)
            f.write("".join(f"{ti:.3f},{ai:.6e}\n" for ti, ai in zip(t, a)))


def run(excitation, duration_s):
    """Wall time (s) and peak RSS (MB) of one `simulate` (or, for excitation None, one `ride`) in its own
    child process."""
    t0 = time.perf_counter()
    if excitation is None:
        command = [BIN, "ride", "postures/vehicles/half-car.yaml", "--road", "iso8608:C", "--speed", "20",
                   "--duration", str(duration_s)]
    else:
        command = [BIN, "simulate", "postures/normal-backrest-20.yaml", "--excitation", excitation,
                   "--duration", str(duration_s), "-o", "/dev/null"]
    child = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        raise SystemExit(f"seatdyn {command[1]} ({excitation or 'ride'}) exited {child.returncode}")
    return time.perf_counter() - t0, usage.ru_maxrss / 1024.0  # kB on Linux


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("durations", nargs="*", type=float, help="more durations (s)")
    parser.add_argument("--only", choices=["random", "file", "ride"], help="one excitation (or the ride) only")
    parser.add_argument("--write-record", metavar="CSV", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write_record:  # the child that writes a record (see the module comment)
        write_record(args.write_record, args.durations[0])
        return
    durations = sorted([60.0, 600.0, 3600.0] + args.durations)
    kinds = [args.only] if args.only else ["random", "file", "ride"]
    print(f"{'excitation':>10} {'simulated (s)':>14} {'wall (s)':>9} {'peak RSS (MB)':>14}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for d in durations:
            for kind in kinds:
                if kind == "ride":
                    spec = None
                elif kind == "random":
                    spec = "seat:z=random(band=0.5:20,rms=1,seed=3)"
                else:
                    path = os.path.join(tmp, "record.csv")
                    subprocess.run([sys.executable, __file__, "--write-record", path, str(d)], check=True)
                    spec = f"seat:z=file(path={path},column=a_z)"
                wall, mb = run(spec, d)
                print(f"{kind:>10} {d:>14g} {wall:>9.1f} {mb:>14.1f}", flush=True)


if __name__ == "__main__":
    main()

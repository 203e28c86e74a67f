#!/usr/bin/env python3
"""Peak memory of long simulations (issue: constant memory for long runs).

Runs `seatdyn simulate` of the occupant (normal-backrest-20, random seat:z vibration, 1 ms steps) for
several durations, writing the CSV to /dev/null, and prints the peak resident set size of each run
(getrusage of the child). Memory that stays flat as the duration grows is what streaming promises.

    python3 benches/memory.py                 # 60 s, 600 s, 3600 s
    python3 benches/memory.py 28800           # add 8 h (about 6 minutes on one core)
    SEATDYN=path/to/seatdyn python3 benches/memory.py
"""
import os
import resource
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("SEATDYN", os.path.join(ROOT, "target", "release", "seatdyn"))


def peak_rss_mb(duration_s):
    """Wall time (s) and peak RSS (MB) of one run in its own child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t0 = time.perf_counter()
    subprocess.run(
        [BIN, "simulate", "postures/normal-backrest-20.yaml",
         "--excitation", "seat:z=random(band=0.5:20,rms=1,seed=3)",
         "--duration", str(duration_s), "-o", "/dev/null"],
        cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    # ru_maxrss of the children is the largest of any child so far (kB on Linux); runs go shortest first.
    return wall, max(peak, before) / 1024.0


def main():
    durations = [60, 600, 3600] + [float(a) for a in sys.argv[1:]]
    print(f"{'simulated (s)':>14} {'wall (s)':>9} {'peak RSS (MB)':>14}")
    for d in sorted(durations):
        wall, mb = peak_rss_mb(d)
        print(f"{d:>14g} {wall:>9.1f} {mb:>14.1f}")


if __name__ == "__main__":
    main()

"""The worked example of docs/python.md: two postures' seat-to-head transmissibility and apparent mass in
one figure, a ride of the half car and the ISO 2631-1 exposure of a simulated head acceleration.

Run from the repository root:  python python/examples/compare_postures.py [OUT.png]
"""

import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")  # headless: the figure goes to a file
import matplotlib.pyplot as plt

import seatdyn

out = sys.argv[1] if len(sys.argv) > 1 else "compare-postures.png"
freqs = np.geomspace(0.5, 20, 200)  # Hz

# Two postures, their linear responses to vertical seat vibration.
fig, (stht, am) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
for path in ["postures/normal-no-backrest.yaml", "postures/normal-backrest-20.yaml"]:
    posture = seatdyn.load(path)
    h = posture.frf(freqs, input="seat:z")  # dict of complex numpy arrays, keyed by quantity
    mass = posture.check()["total_mass_kg"]
    stht.plot(freqs, np.abs(h["T_head_z"]), label=posture.name)
    am.plot(freqs, np.abs(h["AM_seat_pan_z"]) / mass, label=posture.name)
    natural = posture.modes(undamped=True)["frequency_hz"]  # √eig(K, M)/2π, Hz
    peak = np.abs(h["T_head_z"]).argmax()
    print(f"{posture.name}: {mass:.1f} kg, |STHT| peak {np.abs(h['T_head_z'][peak]):.2f} at {freqs[peak]:.2f} Hz, "
          f"first natural frequencies {', '.join(f'{x:.2f}' for x in natural[:3])} Hz")
stht.set_ylabel("|STHT| (head z / seat z)")
am.set_ylabel("|apparent mass| / body mass")
am.set_xlabel("frequency (Hz)")
for ax in (stht, am):
    ax.set_xscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"figure written to {out}")

# A ride: the half car with an occupant on an ISO 8608 class C road at 20 m/s (exact, linear).
ride = seatdyn.ride("postures/vehicles/half-car-normal-backrest-20.yaml", "iso8608:C", 20.0, spectral=True)
head = ride["sensors"]["head"]["z"]
print(f"ride on ISO 8608 class {ride['road']['class']} at {ride['speed_m_s']} m/s ({ride['method']}): "
      f"head a_w = {head['a_w']:.3f} m/s² ({head['weighting']})")

# An exposure: 20 s of random seat vibration, the head's vertical acceleration judged by ISO 2631-1.
posture = seatdyn.load("postures/normal-backrest-20.yaml")
run = posture.simulate("seat:z=random(band=0.5:20,rms=1,seed=1)", duration=20.0)
e = seatdyn.exposure(run["time_s"], run["a_head_z"], "Wk", column="a_head_z", exposure_h=[8])
print(f"head: a_w = {e['a_w']:.3f} m/s², VDV = {e['vdv']:.3f} m/s^1.75, crest factor {e['crest_factor']:.2f}; "
      f"A(8) = {e['daily']['a8']:.3f} m/s² over 8 h; {e['comfort']}")

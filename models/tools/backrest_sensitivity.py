#!/usr/bin/env python3
"""How the backrest effect (the 12 deg backrest's seat-pan apparent-mass peak minus the no-backrest one's, the
`backrest_angle_effect` check; Wang et al. 2004 measured about +0.49 Hz) depends on each back parameter and on
the buttock's backrest ratio: each value x0.8 and x1.25 in normal-backrest-12, one at a time, through
`seatdyn compare` (linear model, seat:z). Prints a Markdown table; models/README.md quotes it.

    python3 models/tools/backrest_sensitivity.py [path/to/seatdyn]
"""
import csv
import io
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "release", "seatdyn")
# (label, coupling names, component, key): the key of `component: { ... }`; `series.K` inside its series.
PARAMS = [
    ("back normal stiffness", ("lumbar_back", "thoracic_back"), "normal", "stiffness"),
    ("back normal damping", ("lumbar_back", "thoracic_back"), "normal", "damping"),
    ("back shear stiffness (tissue)", ("lumbar_back", "thoracic_back"), "shear", "stiffness"),
    ("back shear damping (tissue)", ("lumbar_back", "thoracic_back"), "shear", "damping"),
    ("back slip damping (series)", ("lumbar_back", "thoracic_back"), "shear", "series.damping"),
    ("buttock k1 (carries the x1.4 backrest ratio)", ("ischial",), "normal", "stiffness"),
]


def scaled(text, couplings, component, key, factor):
    out, cur = [], None
    for line in text.split("\n"):
        m = re.match(r"\s*- name: (\w+)", line)
        if m:
            cur = m.group(1)
        if cur in couplings and re.match(rf"\s*{component}:\s*\{{", line):
            if key.startswith("series."):
                m = re.search(rf"series: \{{[^}}]*?\b{key[7:]}: ([-\d.e+]+)", line)
            else:   # the component's own value comes before its `series`
                m = re.search(rf"\b{key}: ([-\d.e+]+)", line)
            if m is None:
                sys.exit(f"{cur}.{component}.{key} not found in: {line}")
            line = line[:m.start(1)] + repr(float(m.group(1)) * factor) + line[m.end(1):]
        out.append(line)
    return "\n".join(out)


def peaks(paths):
    r = subprocess.run([EXE, "compare", *paths], capture_output=True, text=True, check=True)
    return {row["posture"]: float(row["am_peak_hz"]) for row in csv.DictReader(io.StringIO(r.stdout))}


def main():
    base = open(os.path.join(ROOT, "postures", "normal-backrest-12.yaml")).read()
    with tempfile.TemporaryDirectory(dir=os.path.join(ROOT, "postures")) as tmp:
        files = []
        for i, (label, cs, comp, key) in enumerate(PARAMS):
            for f in (0.8, 1.25):
                text = scaled(base, cs, comp, key, f).replace("model: ../models", "model: ../../models")
                text = re.sub(r"^name: .*$", f"name: v{i}-{f}", text, flags=re.M)
                path = os.path.join(tmp, f"v{i}-{f}.yaml")
                open(path, "w").write(text)
                files.append(path)
        none = os.path.join(ROOT, "postures", "normal-no-backrest.yaml")
        p = peaks([none, os.path.join(ROOT, "postures", "normal-backrest-12.yaml"), *files])
    effect = p["normal-backrest-12"] - p["normal-no-backrest"]
    print(f"backrest effect {effect:+.3f} Hz (12 deg {p['normal-backrest-12']:.3f} Hz, none {p['normal-no-backrest']:.3f} Hz; data +0.49 Hz)\n")
    print("| parameter (both back contacts) | x0.8 | x1.25 |")
    print("|---|---|---|")
    for i, (label, *_rest) in enumerate(PARAMS):
        d = [p[f"v{i}-{f}"] - p["normal-backrest-12"] for f in (0.8, 1.25)]
        print(f"| {label} | {d[0]:+.3f} Hz | {d[1]:+.3f} Hz |")


if __name__ == "__main__":
    main()

"""simulate and exposure against `seatdyn simulate` and `seatdyn exposure --json`."""

import json
import warnings

import numpy as np
import pytest

import seatdyn
from conftest import read_csv

CASES = [
    ("postures/normal-backrest-20.yaml", ["seat:z=sine(freq=4,accel=1)"], 2.0),
    ("postures/normal-no-backrest.yaml", ["seat:z=random(band=0.5:20,rms=1,seed=3)"], 2.0),
    ("postures/vehicles/quarter-car.yaml", None, 1.0),
]


def columns(text):
    rows = read_csv(text)
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


@pytest.mark.parametrize("path,excitation,duration", CASES)
def test_simulate_equals_cli(cli, path, excitation, duration):
    posture = seatdyn.load(path)
    if excitation is None:
        excitation = [f"{posture.inputs[0]}=sine(freq=3,accel=0.5)"]
    args = ["simulate", path, "--duration", duration]
    for e in excitation:
        args += ["--excitation", e]
    want = columns(cli(*args).stdout)
    got = posture.simulate(excitation, duration=duration)
    assert list(got) == list(want)
    for k, v in want.items():
        scale = max(np.max(np.abs(v)), 1e-300)
        assert np.max(np.abs(got[k] - v)) <= 1e-9 * scale, k


def test_simulate_options_and_errors():
    posture = seatdyn.load("postures/normal-backrest-20.yaml")
    run = posture.simulate("seat:z=sine(freq=2,accel=1)", 0.2, 2e-3, output_every=2)
    assert np.allclose(np.diff(run["time_s"]), 4e-3)
    with pytest.raises(ValueError, match="seat:q"):
        posture.simulate("seat:q=sine(freq=2,accel=1)", 0.1)
    with pytest.raises(ValueError, match="unilateral"):
        posture.simulate("seat:z=sine(freq=2,accel=1)", 0.1, contact="sticky")
    with pytest.raises(TypeError):
        posture.simulate("seat:z=sine(freq=2,accel=1)", 0.1, engine="rapier")


def test_monitor_findings_are_warnings(cli):
    # 1.1 g at 2 Hz throws the body off the seat: the CLI warns of the flight on stderr, Python issues
    # the same message as a SeatdynWarning. The example body: the occupant's tissue chains (a massless node
    # with a bounded slip damper) find no implicit step at its lift-off from this preload (the integrator's
    # known limit, docs/model-format.md), so that run ends in an error, which the CLI and Python share too.
    path, spec = "postures/example-upright.yaml", "seat:z=sine(freq=2,accel=11)"
    stderr = cli("simulate", path, "--excitation", spec, "--duration", 1.2).stderr
    expected = [l[len("warning: "):] for l in stderr.splitlines() if l.startswith("warning: ")]
    assert any("lost contact" in w for w in expected), stderr
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        seatdyn.load(path).simulate(spec, 1.2)
    got = [str(w.message) for w in caught if issubclass(w.category, seatdyn.SeatdynWarning)]
    assert got == expected


@pytest.mark.parametrize("weighting,k", [("Wk", 1.0), ("Wd", 1.4), ("Wf", 1.0)])
def test_exposure_equals_cli(cli, tmp_path, weighting, k):
    record = tmp_path / "run.csv"
    cli("simulate", "postures/normal-backrest-20.yaml", "--excitation",
        "seat:z=random(band=0.5:20,rms=1,seed=2)", "--duration", 8, "-o", record)
    out = tmp_path / "exposure.json"
    cli("exposure", record, "--signal", f"a_head_z:{weighting}:{k}", "--exposure-h", 8, "--json", out)
    want = json.loads(out.read_text())
    data = columns(record.read_text())
    got = seatdyn.exposure(data["time_s"], data["a_head_z"], weighting, k, column="a_head_z", exposure_h=[8])
    signal = want["signals"][0]
    for key, value in signal.items():
        if isinstance(value, float):
            assert got[key] == pytest.approx(value, rel=1e-9, abs=0), key
        else:
            assert got[key] == value, key
    for key in ("sampling_rate_hz", "duration_s"):
        assert got[key] == pytest.approx(want[key], rel=1e-9)
    assert got["comfort"] == want["comfort"]
    for key, value in want["daily"].items():
        assert got["daily"][key] == (pytest.approx(value, rel=1e-9) if isinstance(value, float) else value)


def test_exposure_bad_arguments():
    t = np.arange(0, 2, 1e-3)
    with pytest.raises(ValueError, match="weighting"):
        seatdyn.exposure(t, np.sin(t), "Wz")
    with pytest.raises(ValueError, match="positive"):
        seatdyn.exposure(t, np.sin(t), "Wk", -1.0)
    with pytest.raises(ValueError, match="samples"):
        seatdyn.exposure(t, np.sin(t[:-1]))
    with pytest.raises(ValueError, match="increase"):
        seatdyn.exposure(t[::-1], np.sin(t))
    with pytest.raises(ValueError, match="exposure-h"):
        seatdyn.exposure(t, np.sin(t), exposure_h=[25])

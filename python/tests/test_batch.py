"""ride and validate against `seatdyn ride --json` and `seatdyn validate --report`."""

import json

import pytest

import seatdyn
from conftest import read_json


def assert_close(got, want, rel, where=""):
    if isinstance(want, dict):
        assert isinstance(got, dict) and sorted(got) == sorted(want), where
        for k in want:
            assert_close(got[k], want[k], rel, f"{where}.{k}")
    elif isinstance(want, list):
        assert isinstance(got, list) and len(got) == len(want), where
        for i, (g, w) in enumerate(zip(got, want)):
            assert_close(g, w, rel, f"{where}[{i}]")
    elif isinstance(want, float):
        assert got == pytest.approx(want, rel=rel, abs=1e-300), where
    else:
        assert got == want, where


RIDES = [
    ("postures/vehicles/quarter-car.yaml", "iso8608:C", 20.0, True, None),
    ("postures/vehicles/half-car.yaml", "iso8608:D", 25.0, True, None),
    ("postures/vehicles/half-car.yaml", "bump:height=0.05,length=0.5", 5.0, False, None),
    ("postures/vehicles/quarter-car.yaml", "iso8608:C", 20.0, False, 20.0),
]


@pytest.mark.parametrize("path,road,speed,spectral,duration", RIDES)
def test_ride_equals_cli(cli, tmp_path, path, road, speed, spectral, duration):
    out = tmp_path / "ride.json"
    args = ["ride", path, "--road", road, "--speed", speed, "--json", out]
    if spectral:
        args.append("--spectral")
    if duration is not None:
        args += ["--duration", duration, "--seed", 1]
    cli(*args)
    got = seatdyn.ride(path, road, speed, spectral=spectral, duration=duration, seed=1)
    assert_close(got, read_json(out), 1e-9)


def test_ride_bad_arguments():
    with pytest.raises(ValueError, match="kind of road"):
        seatdyn.ride("postures/vehicles/quarter-car.yaml", "gravel:C", 20.0)
    with pytest.raises(ValueError, match="--speed"):
        seatdyn.ride("postures/vehicles/quarter-car.yaml", "iso8608:C", -3.0)
    with pytest.raises(ValueError, match="random road"):
        seatdyn.ride("postures/vehicles/quarter-car.yaml", "bump:height=0.05,length=0.5", 5.0)


def test_validate_equals_cli(cli, tmp_path):
    paths = ["postures/normal-no-backrest.yaml", "postures/normal-backrest-20.yaml"]
    report = tmp_path / "report"
    done = cli("validate", *paths, "--dataset", "data/biodynamics/curves", "--report", report, check=False)
    assert done.returncode in (0, 1), done.stderr
    got = seatdyn.validate(paths, dataset="data/biodynamics/curves")
    want = read_json(report / "results.json")
    assert_close(list(got), want, 1e-12)
    assert got.passed == (done.returncode == 0)
    curves = read_json(report / "curves.json")
    for row in curves:
        row.pop("plot")
    for row in got.curves:
        assert row.pop("plot") is None
    assert_close(got.curves, curves, 1e-12)


def test_validate_missing_posture_is_load_error(tmp_path):
    with pytest.raises(seatdyn.LoadError):
        seatdyn.validate([tmp_path / "nope.yaml"])

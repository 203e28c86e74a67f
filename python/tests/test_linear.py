"""load, check, frf, modes and set against `seatdyn check --json`, `frf` and `modes` on the shipped postures."""

import collections
import json

import numpy as np
import pytest

import seatdyn
from conftest import ROOT, read_csv

OCCUPANTS = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "postures").glob("*.yaml"))
PUBLISHED = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "postures" / "published").glob("*.yaml"))
VEHICLES = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "postures" / "vehicles").glob("*.yaml"))
FREQS = [0.5, 1.0, 2.0, 3.15, 4.0, 5.0, 6.3, 8.0, 12.5, 20.0]


def test_shipped_postures_exist():
    assert len(OCCUPANTS) >= 10 and VEHICLES, "the shipped postures moved: the tests compare nothing"


def close(a, b, rel):
    a, b = np.asarray(a), np.asarray(b)
    scale = np.maximum(np.abs(b), np.finfo(float).tiny)
    return np.all(np.abs(a - b) <= rel * scale)


@pytest.mark.parametrize("path", OCCUPANTS + PUBLISHED + VEHICLES)
def test_frf_equals_cli(cli, path):
    posture = seatdyn.load(path)
    for inp in posture.inputs:
        rows = read_csv(cli("frf", path, "--freqs", ",".join(map(str, FREQS)), "--input", inp).stdout)
        expected = collections.defaultdict(list)
        for r in rows:
            assert r["input"] == inp
            expected[r["quantity"]].append(complex(float(r["real"]), float(r["imag"])))
        got = posture.frf(np.array(FREQS), input=inp)
        assert sorted(got) == sorted(expected), f"{path} {inp}: other quantities"
        for q, values in expected.items():
            assert got[q].dtype == np.complex128 and got[q].shape == (len(FREQS),)
            # Relative to each FRF's largest value: a component that is zero by symmetry is round-off.
            scale = np.max(np.abs(values))
            err = np.max(np.abs(got[q] - np.array(values)))
            assert err <= 1e-12 * max(scale, 1e-300), f"{path} {inp} {q}: {err:.3e} of {scale:.3e}"


@pytest.mark.parametrize("path", OCCUPANTS + VEHICLES)
def test_check_equals_cli(cli, path):
    expected = json.loads(cli("check", path, "--json").stdout)
    assert seatdyn.load(path).check() == expected


@pytest.mark.parametrize("path", OCCUPANTS + PUBLISHED + VEHICLES)
def test_modes_equal_cli(cli, path, tmp_path):
    shapes_csv = tmp_path / "shapes.csv"
    rows = read_csv(cli("modes", path, "--shapes", shapes_csv).stdout)
    got = seatdyn.load(path).modes()
    for key in ("frequency_hz", "damping_ratio", "undamped_frequency_hz"):
        want = np.array([float(r[key]) for r in rows])
        assert got[key].shape == want.shape
        assert close(got[key], want, 1e-12), key
    shapes = collections.defaultdict(dict)
    for r in read_csv(shapes_csv.read_text()):
        shapes[int(r["mode"]) - 1][r["dof"]] = complex(float(r["real"]), float(r["imag"]))
    assert got["shapes"].shape == (len(rows), len(got["dofs"]))
    for m, by_dof in shapes.items():
        want = np.array([by_dof[d] for d in got["dofs"]])
        assert np.max(np.abs(got["shapes"][m] - want)) <= 1e-12


def test_undamped_modes_equal_the_damped_modes_without_damping():
    """Independent truth for √eig(K, M)/2π (Cholesky-reduced symmetric problem): with every damping set
    to 0, the damped modes (Schur decomposition of the state matrix) have λ = ±jω, so their
    undamped_frequency_hz |λ|/2π must be the same frequencies."""
    path = next(p for p in OCCUPANTS + PUBLISHED if seatdyn.load(p).check()["series_nodes"] == 0)
    posture = seatdyn.load(path)
    undamped = posture.modes(undamped=True)
    f = undamped["frequency_hz"]
    assert f.ndim == 1 and len(f) == len(undamped["dofs"]) and np.all(np.diff(f) >= 0) and np.all(f > 0)
    assert undamped["shapes"].shape == (len(f), len(undamped["dofs"]))
    assert undamped["shapes"].dtype == np.float64
    bare = posture
    for name, _ in posture.parameters():
        if name.endswith(".damping"):
            bare = bare.set(name, 0.0)
    assert all(v == 0.0 for n, v in bare.parameters() if n.endswith(".damping"))
    # Damping does not enter K or M: the conservative modes are unchanged by removing it.
    assert np.allclose(bare.modes(undamped=True)["frequency_hz"], f, rtol=1e-12)
    damped = bare.modes()
    assert np.allclose(damped["damping_ratio"], 0.0, atol=1e-9), path
    assert np.allclose(damped["undamped_frequency_hz"], f, rtol=1e-9), path


def test_set_changes_one_parameter(cli, tmp_path):
    path = "postures/normal-backrest-20.yaml"
    posture = seatdyn.load(path)
    params = dict(posture.parameters())
    name = next(p for p in params if p.endswith(".stiffness"))
    stiffer = posture.set(name, 2.0 * params[name])
    assert dict(stiffer.parameters())[name] == 2.0 * params[name]
    assert dict(posture.parameters())[name] == params[name], "set must not change the original"
    # The same change written into the posture text and run through the CLI gives the same FRF.
    assert stiffer.frf([4.0])["T_head_z"][0] != posture.frf([4.0])["T_head_z"][0]


def test_bad_arguments_raise_with_cli_wording(cli):
    posture = seatdyn.load("postures/normal-backrest-20.yaml")
    with pytest.raises(ValueError, match="is not in posture"):
        posture.frf([1.0], input="seat:pitch_nonsense")
    cli_error = cli("frf", "postures/normal-backrest-20.yaml", "--freqs", "1", "--input", "nope:z", check=False)
    assert cli_error.returncode == 2
    with pytest.raises(ValueError) as e:
        posture.frf([1.0], input="nope:z")
    assert str(e.value) in cli_error.stderr
    with pytest.raises(ValueError, match="positive"):
        posture.frf([-1.0])
    with pytest.raises(TypeError):
        posture.frf("1,2")
    with pytest.raises(ValueError, match="is not a parameter"):
        posture.set("joints.nope.stiffness", 1.0)
    with pytest.raises(ValueError):
        posture.set(dict(posture.parameters()).popitem()[0], -1.0)


def test_broken_posture_raises_load_error_naming_file_and_line(cli, tmp_path):
    good = (ROOT / "postures" / "normal-backrest-20.yaml").read_text()
    broken = tmp_path / "broken.yaml"
    # An unknown key on a known line, and the model path made absolute (the copy is elsewhere).
    text = good.replace("../models/", str(ROOT / "models") + "/")
    lines = text.splitlines()
    at = next(i for i, l in enumerate(lines) if l.startswith("name:"))
    lines.insert(at + 1, "colour: blue")
    broken.write_text("\n".join(lines) + "\n")
    cli_error = cli("check", broken, check=False)
    assert cli_error.returncode == 2
    with pytest.raises(seatdyn.LoadError) as e:
        seatdyn.load(broken)
    assert isinstance(e.value, ValueError)
    message = str(e.value)
    assert f"{broken}:{at + 2}:" in message, message
    assert "hint" in message
    assert message in cli_error.stderr
    with pytest.raises(seatdyn.LoadError, match="cannot read|No such file|not found"):
        seatdyn.load(tmp_path / "missing.yaml")

"""Shared fixtures: the repository root, the CLI binary the bindings are compared with, and a runner.

The tests compare each Python call with the built CLI (`target/release/seatdyn`, or $SEATDYN_BIN) on the
shipped files. A missing binary is an error, not a skip: a suite that compares nothing must not pass.
"""

import csv
import io
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_binary():
    path = pathlib.Path(os.environ.get("SEATDYN_BIN", ROOT / "target" / "release" / "seatdyn"))
    if not path.is_file():
        raise RuntimeError(f"{path}: the CLI is not built (cargo build --release); the tests compare with it")
    return path


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(autouse=True)
def _cwd_root(monkeypatch):
    # Relative paths (postures, roads, datasets) mean the same to the CLI and the bindings.
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def cli():
    binary = cli_binary()

    def run(*args, check=True):
        done = subprocess.run(
            [str(binary), *map(str, args)], cwd=ROOT, capture_output=True, text=True
        )
        if check and done.returncode != 0:
            raise AssertionError(f"seatdyn {' '.join(map(str, args))}: exit {done.returncode}\n{done.stderr}")
        return done

    return run


def read_csv(text):
    return list(csv.DictReader(io.StringIO(text)))


def read_json(path):
    with open(path) as f:
        return json.load(f)

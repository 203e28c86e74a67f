"""The worked example of docs/python.md runs and writes its figure."""

import os
import subprocess
import sys

import pytest

from conftest import ROOT


def test_worked_example_runs(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "compare.png"
    done = subprocess.run(
        [sys.executable, str(ROOT / "python" / "examples" / "compare_postures.py"), str(out)],
        cwd=ROOT, capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert done.returncode == 0, done.stderr
    assert out.stat().st_size > 10_000
    assert "head: a_w =" in done.stdout and "ride on ISO 8608 class C" in done.stdout

"""seatdyn from Python: the seated human body under whole-body vibration.

The same engine as the ``seatdyn`` command line (one Rust library, two thin shells): load a posture, take
its frequency responses, modes and nonlinear time histories as numpy arrays, judge records by ISO 2631-1,
ride vehicles on roads and validate postures against published biodynamic data. Units are SI (m, kg, s,
N, rad; frequencies in Hz); axes are ISO 2631-1 basicentric (x forward, z up). See docs/python.md.

    >>> import numpy as np, seatdyn
    >>> p = seatdyn.load("postures/normal-backrest-20.yaml")
    >>> h = p.frf(np.linspace(0.5, 20, 200))["T_head_z"]      # complex, seat-to-head transmissibility
"""

from ._seatdyn import (
    LoadError,
    Posture,
    SeatdynWarning,
    __version__,
    exposure,
    load,
    ride,
)
from ._seatdyn import validate as _validate

__all__ = [
    "LoadError",
    "Posture",
    "SeatdynWarning",
    "ValidationResults",
    "__version__",
    "exposure",
    "load",
    "ride",
    "validate",
]


class ValidationResults(list):
    """The rows of ``seatdyn validate``'s results.json (a list of dicts), with ``.curves``: the rows of
    curves.json (one per dataset and posture compared; their ``plot`` is None, as no report is written)."""

    def __init__(self, results, curves):
        super().__init__(results)
        self.curves = curves

    @property
    def passed(self):
        """Whether every applicable check passed (the CLI's exit status 0)."""
        return all(r["passed"] or not r["applicable"] for r in self)


def validate(paths, dataset=None):
    """validate(paths, dataset=None) -> ValidationResults

    Every validation check of ``seatdyn validate PATHS... [--dataset DATASET...]`` on the postures at
    ``paths`` (a path or a list), against data/biodynamics/targets.yaml and the curve datasets (folders of
    ``*.csv`` with ``<stem>.yaml`` sidecars, or CSV files). Returns the rows of results.json: ``id``,
    ``posture``, ``quantity``, ``measured`` (in the unit ``quantity`` names; None when not applicable),
    ``target``, ``applicable``, ``passed``, ``note``; ``.curves`` holds the rows of curves.json.
    A posture or dataset that does not load raises ``LoadError``.
    """
    import os

    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    if isinstance(dataset, (str, os.PathLike)):
        dataset = [dataset]
    results, curves = _validate(list(paths), None if dataset is None else list(dataset))
    return ValidationResults(results, curves)

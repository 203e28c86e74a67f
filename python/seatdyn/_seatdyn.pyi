"""Type stubs of the native module seatdyn._seatdyn (the Rust bindings). Units: SI, frequencies in Hz."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, "os.PathLike[str]"]
_Floats = Union[Sequence[float], npt.NDArray[np.float64]]

class LoadError(ValueError):
    """A posture, assembly, URDF or dataset that does not load, or a posture without static equilibrium.
    The message is the CLI's: ``file:line:col: what`` and a hint."""

class SeatdynWarning(UserWarning):
    """What the CLI prints as ``warning: ...`` (joints outside their limits, lift-off, instability)."""

def load(path: _Path) -> "Posture":
    """Load, validate and prepare (static equilibrium) a posture or assembly; raises LoadError."""

class Posture:
    """A posture at its static equilibrium. Immutable: ``set`` returns a new one."""

    @property
    def name(self) -> str:
        """The posture's ``name:``."""
    @property
    def path(self) -> "os.PathLike[str]":
        """The file it was loaded from (a pathlib.Path)."""
    @property
    def dofs(self) -> List[str]:
        """The generalised coordinates (columns of the mode shapes)."""
    @property
    def inputs(self) -> List[str]:
        """The inputs, ``channel:direction`` (``seat:z``, ...)."""
    def parameters(self) -> List[Tuple[str, float]]:
        """The spring parameter paths ``set`` accepts and their values (N/m, N·s/m, N·m/rad, N·m·s/rad)."""
    def check(self) -> Dict[str, Any]:
        """``seatdyn check --json``: dofs, series_nodes, total_mass_kg (kg), support_loads_n
        ({support: {"x", "z"}}, N, force on the body), joints_outside_limits."""
    def set(self, path: str, value: float) -> "Posture":
        """A new posture with one parameter (``joints.lumbar.stiffness``, SI units) changed."""
    def frf(self, freqs: _Floats, input: str = "seat:z") -> Dict[str, npt.NDArray[np.complex128]]:
        """Complex FRFs at ``freqs`` (Hz) for one input, keyed by quantity: ``T_<sensor>_<x|z|pitch>``
        (transmissibility, 1; rad/s² per m/s² for pitch), ``AM_<support>_<x|z>`` (apparent mass, kg),
        ``DPMI_<support>_<x|z>`` (driving-point impedance, N·s/m); ``seatdyn frf``'s real + 1j*imag."""
    def modes(self, undamped: bool = False) -> Dict[str, Any]:
        """Damped modes as ``seatdyn modes``: frequency_hz (Im λ/2π, Hz), damping_ratio,
        undamped_frequency_hz (|λ|/2π, Hz), eigenvalue (λ, rad/s), shapes (modes × dofs, complex), dofs.
        ``undamped=True``: conservative modes √eig(K, M)/2π (frequency_hz, Hz) with mass-normalised
        real shapes."""
    def simulate(
        self,
        excitation: Union[str, Sequence[str]],
        duration: Optional[float] = None,
        dt: Optional[float] = None,
        *,
        output_every: int = 1,
        adaptive: Optional[float] = None,
        rho_inf: Optional[float] = None,
        contact: str = "unilateral",
    ) -> Dict[str, npt.NDArray[np.float64]]:
        """``seatdyn simulate``: time_s (s) and the CSV's columns a_* (m/s², rad/s²), F_* (N), q_* (m, rad),
        u_* (m/s²). ``excitation`` in the CLI's syntax; duration and dt in s."""

def exposure(
    time_s: _Floats,
    accel: _Floats,
    weighting: str = "Wk",
    k: float = 1.0,
    *,
    column: str = "accel",
    exposure_h: Optional[Sequence[float]] = None,
) -> Dict[str, Any]:
    """ISO 2631-1 evaluation of one record (m/s²) at uniformly spaced ``time_s`` (s), as the signal
    entry of ``seatdyn exposure --json``: a_w, mtvv (m/s²), vdv, evdv (m/s^1.75), crest_factor,
    msdv (Wf), with sampling_rate_hz, duration_s, comfort and (exposure_h, h) daily."""

def ride(
    path: _Path,
    road: str,
    speed: float,
    spectral: bool = True,
    duration: Optional[float] = None,
    seed: int = 1,
    *,
    dt: Optional[float] = None,
    points: Optional[int] = None,
    exposure_h: Optional[float] = None,
) -> Dict[str, Any]:
    """``seatdyn ride --json``: road, speed_m_s (m/s), method, sensors ({sensor: {dir: {rms, a_w
    (m/s²), weighting, vdv (m/s^1.75)}}}), seat, ...; duration and dt in s."""

def validate(
    paths: Sequence[_Path], dataset: Optional[Sequence[_Path]] = None
) -> Tuple[List[Dict[str, Any]], List[Dict[str, Any]]]:
    """The rows of results.json and curves.json of ``seatdyn validate`` (use seatdyn.validate)."""

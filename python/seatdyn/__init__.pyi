import os
from typing import Any, Dict, List, Sequence, Union

from ._seatdyn import (
    LoadError as LoadError,
    Posture as Posture,
    SeatdynWarning as SeatdynWarning,
    __version__ as __version__,
    exposure as exposure,
    load as load,
    ride as ride,
)

_Path = Union[str, "os.PathLike[str]"]

class ValidationResults(List[Dict[str, Any]]):
    """results.json's rows; ``.curves``: curves.json's rows."""

    curves: List[Dict[str, Any]]
    @property
    def passed(self) -> bool: ...

def validate(
    paths: Union[_Path, Sequence[_Path]],
    dataset: Union[None, _Path, Sequence[_Path]] = None,
) -> ValidationResults:
    """Every check of ``seatdyn validate`` on the postures (results.json rows; ``.curves``)."""

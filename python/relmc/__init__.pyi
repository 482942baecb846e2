# Type stub of the relmc package (python/relmc/__init__.py documents each function; docs/python.md is the guide).
from os import PathLike
from typing import Any, Callable, Literal, Mapping, Sequence, TypedDict

import numpy as np
import numpy.typing as npt
import pandas as pd

from ._results import Results as Results

__version__: str
__commit__: str
STATUS: dict[int, str]

class InputError(ValueError): ...
class PredictionError(RuntimeError): ...

Velocity = Literal["rotating", "inertial"]
Chief = Mapping[str, float | npt.ArrayLike] | np.ndarray | pd.DataFrame | pd.Series
Constants = Literal["egm2008", "hou2012", "zhang2002"] | Mapping[str, Any]

class Spacecraft(TypedDict, total=False):
    cd_area_over_mass: tuple[float, float]
    cr_area_over_mass: tuple[float, float]

class InitResult(TypedDict):
    rotating: npt.NDArray[np.float64]
    inertial: npt.NDArray[np.float64]
    valid: npt.NDArray[np.bool_]

class RunResult(TypedDict):
    path: str
    samples_total: int
    samples_done: int
    samples_this_run: int
    interrupted: bool
    seconds: float
    threads: int
    already_complete: bool
    summary: str

def propagate(
    model: str,
    chief: Chief,
    deputies: npt.NDArray[np.float64],
    times: npt.NDArray[np.float64],
    *,
    velocity: Velocity = "rotating",
    output_velocity: Velocity | None = None,
    forces: Sequence[str] | str | None = None,
    force_options: Mapping[str, Any] | None = None,
    epoch: str | None = None,
    moon_inclination_deg: float = 0.0,
    moon_phase_deg: float = 0.0,
    spacecraft: Spacecraft | None = None,
    constants: Constants = "egm2008",
    options: Mapping[str, float | bool | str] | None = None,
    accuracy: float = 1e-9,
    integrator: Literal["rkn86", "dop853", "cvode"] | None = None,
    rtol: float = 0.0,
    threads: int = 0,
    out: npt.NDArray[np.float64] | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.uint8]]: ...
def init(
    rule: str,
    chief: Chief,
    deputies: npt.NDArray[np.float64],
    *,
    params: Mapping[str, float | npt.ArrayLike] | None = None,
    velocity: Velocity = "rotating",
    forces: Sequence[str] | str | None = None,
    force_options: Mapping[str, Any] | None = None,
    epoch: str | None = None,
    moon_inclination_deg: float = 0.0,
    moon_phase_deg: float = 0.0,
    spacecraft: Spacecraft | None = None,
    constants: Constants = "egm2008",
    threads: int = 0,
) -> InitResult: ...
def run(
    study: str | PathLike[str] | Mapping[str, Mapping[str, Any]],
    *,
    output: str | PathLike[str] | None = None,
    threads: int = 0,
    progress: bool | Callable[[int, int], object] | None = None,
    force: bool = False,
    resume: bool = False,
) -> RunResult: ...
def open(path: str | PathLike[str]) -> Results: ...
def study_toml(study: Mapping[str, Mapping[str, Any]]) -> str: ...
def models() -> list[dict[str, Any]]: ...
def rules() -> list[dict[str, Any]]: ...
def forces() -> list[dict[str, Any]]: ...

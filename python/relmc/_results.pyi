from os import PathLike
from typing import Any

import numpy as np
import pandas as pd

class Results:
    path: str
    attrs: dict[str, Any]
    rules: list[str]
    models: list[str]
    study_toml: str
    time: np.ndarray
    time_units: str
    samples: pd.DataFrame
    sweep: dict[str, np.ndarray]
    sweep_points: np.ndarray | None
    truth: dict[str, pd.DataFrame]
    errors: dict[tuple[str, str], pd.DataFrame]
    summaries: pd.DataFrame
    error_vs_time: Any  # xarray.Dataset, or pandas.DataFrame without xarray
    trajectory_samples: np.ndarray
    def __init__(self, path: str | PathLike[str]) -> None: ...
    def trajectory(self, rule: str, source: str, sample: int) -> pd.DataFrame: ...

def open(path: str | PathLike[str]) -> Results: ...

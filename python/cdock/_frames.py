"""DataFrame export of a run's time series (:meth:`cdock.SimResult.to_pandas`).

Generic over the series: every array of shape ``(N,)`` becomes one column, every ``(N, k)``
array ``k`` columns (``_x, _y, _z`` for ``k == 3``, ``_0 .. _{k-1}`` otherwise), in the
series' order, so columns added to the Rust core's column table appear without changes
here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["component_names", "flat_columns", "series_frame"]

_XYZ = ("x", "y", "z")


def component_names(key: str, width: int) -> list[str]:
    """Column names of the components of vector column ``key`` of ``width`` components."""
    if width == 3:
        return [f"{key}_{axis}" for axis in _XYZ]
    return [f"{key}_{i}" for i in range(width)]


def flat_columns(series: dict[str, npt.NDArray[Any]]) -> dict[str, npt.NDArray[Any]]:
    """One 1-D array per scalar: ``(N,)`` arrays as they are, ``(N, k)`` arrays split into
    their components (see :func:`component_names`).

    Raises
    ------
    ValueError
        An array that is neither ``(N,)`` nor ``(N, k)``, or columns of different lengths.
    """
    out: dict[str, npt.NDArray[Any]] = {}
    rows: int | None = None
    for key, values in series.items():
        a = np.asarray(values)
        if a.ndim not in (1, 2):
            raise ValueError(f"series column {key!r} has shape {a.shape}; expected (N,) or (N, k)")
        if rows is not None and a.shape[0] != rows:
            raise ValueError(f"series column {key!r} has {a.shape[0]} rows, expected {rows}")
        rows = a.shape[0]
        if a.ndim == 1:
            out[key] = a
        else:
            for i, name in enumerate(component_names(key, a.shape[1])):
                out[name] = a[:, i]
    return out


def series_frame(series: dict[str, npt.NDArray[Any]]) -> pd.DataFrame:
    """The series as a pandas DataFrame (one column per scalar, SI units).

    Raises
    ------
    ImportError
        pandas is not installed.
    ValueError
        The series is empty (a :func:`cdock.sweep` result without ``keep_series``) or
        malformed.
    """
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError(
            "SimResult.to_pandas() needs pandas, which is not installed: "
            'pip install "cdock[pandas]" (or pip install pandas)'
        ) from e
    if not series:
        raise ValueError(
            "this result has no time series (cdock.sweep keeps them only with keep_series=True)"
        )
    return pd.DataFrame(flat_columns(series))

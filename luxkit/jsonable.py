"""JSON-ready values: the one rule for NaN, infinities and numpy scalars in luxkit's output.

JSON has no NaN or infinity, so every non-finite float becomes ``None``
(``null``); numpy scalars and arrays become Python numbers and lists. The
library's ``as_dict`` methods and the CLI's ``--json`` output use these.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["finite_or_none", "floats_or_none", "json_ready"]


def finite_or_none(x: object) -> float | None:
    """``float(x)``, or None for None and for a non-finite value.

    >>> finite_or_none(np.float64(2.5)), finite_or_none(float("nan")), finite_or_none(None)
    (2.5, None, None)
    """
    if x is None:
        return None
    f = float(x)  # type: ignore[arg-type]
    return f if math.isfinite(f) else None


def floats_or_none(x: object) -> list[float | None]:
    """``x`` as a list of Python floats, None where not finite.

    >>> floats_or_none(np.array([1.0, np.inf]))
    [1.0, None]
    """
    a = np.asarray(x, dtype=float)
    out = a.tolist()
    if not np.isfinite(a).all():
        out = [v if v - v == 0.0 else None for v in out]
    return out


def json_ready(obj: Any) -> Any:
    """``obj`` with dict keys as strings, tuples and arrays as lists, numpy scalars as
    Python ones and non-finite floats as None, recursively.

    >>> json_ready({1: (np.float32(0.5), np.nan), "n": np.int64(3), "ok": np.bool_(True)})
    {'1': [0.5, None], 'n': 3, 'ok': True}
    """
    if isinstance(obj, dict):
        return {str(k): json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_ready(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        return finite_or_none(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj

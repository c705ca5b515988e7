"""Argument checks shared by every module: finite numbers, angle lists, a number with a unit.

Each check returns the value in the form the caller computes with, or raises
an :class:`~luxkit.errors.InputError` that names the argument, says what was
expected and shows what was found. Vectors and point arrays are checked by
:func:`luxkit.geometry.as_vector3`, :func:`~luxkit.geometry.as_point3`,
:func:`~luxkit.geometry.as_points` and :func:`~luxkit.geometry.unit_vector`;
stored angle lists of a distribution by :mod:`luxkit.distribution`.
"""

from __future__ import annotations

import math
import re

import numpy as np

from .errors import InputError

__all__ = ["check_number", "check_angles", "split_number_unit"]


def _range_text(low: float | None, high: float | None, low_open: bool) -> str:
    parts = []
    if low is not None:
        parts.append(f"{'>' if low_open else '>='} {low:g}")
    if high is not None:
        parts.append(f"<= {high:g}")
    return (" " + " and ".join(parts)) if parts else ""


def check_number(value: object, what: str, *, low: float | None = None,
                 high: float | None = None, low_open: bool = False) -> float:
    """``value`` as a finite float within [low, high] (``(low, high]`` with ``low_open``).

    A bool is not a number here.

    >>> check_number("0.5", "maintenance_factor", low=0.0, high=1.0, low_open=True)
    0.5
    >>> check_number(0.0, "flux_lm", low=0.0, low_open=True)
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: flux_lm must be a finite number > 0, found 0.0
    """
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        x = math.nan
    ok = math.isfinite(x) and not isinstance(value, bool)
    if ok and low is not None:
        ok = x > low if low_open else x >= low
    if ok and high is not None:
        ok = x <= high
    if not ok:
        raise InputError(f"{what} must be a finite number{_range_text(low, high, low_open)}, "
                         f"found {value!r}")
    return x


def check_angles(value: object, what: str) -> np.ndarray:
    """A 1-d float array of finite angles in degrees (a scalar becomes one angle).

    >>> check_angles(90, "planes_deg").tolist()
    [90.0]
    >>> check_angles([0.0, float("nan")], "c_deg")
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: c_deg must be a list of finite angles in degrees, found [0.0, nan]
    """
    try:
        a = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{what} must be numbers in degrees, found {value!r}") from None
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        raise InputError(f"{what} must be a list of finite angles in degrees, found {value!r}")
    return a


_NUMBER_UNIT = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")


def split_number_unit(text: str) -> tuple[float, str] | None:
    """``(value, unit text)`` of a number followed by a unit, or None without a leading number.

    The one pattern of every ``"3.5 m"``, ``"555nm"``, ``"500 lx"`` luxkit reads;
    the value may be an overflow (``inf``) for the caller to refuse.

    >>> split_number_unit(" 2.5e3 lm/W "), split_number_unit("12"), split_number_unit("m")
    ((2500.0, 'lm/W'), (12.0, ''), None)
    """
    m = _NUMBER_UNIT.match(text)
    if m is None:
        return None
    return float(m.group(1)), m.group(2)

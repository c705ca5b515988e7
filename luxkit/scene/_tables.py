"""Reading a scene file's tables: checked values, keys, and where the files may come from.

Every reader takes a :class:`Ctx` (the scene's source name) and the table's place
(``[[luminaire]] #2``) and raises an :class:`~luxkit.InputError` that names both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .._input import confined_path
from ..distribution import Distribution
from ..errors import InputError, LuxkitError
from ..formats import read


class Ctx:
    def __init__(self, source: str):
        self.source = source

    def error(self, where: str, message: str) -> InputError:
        return InputError(f"{self.source}: {where}: {message}" if where else
                          f"{self.source}: {message}")


def table_where(table: str, k: int) -> str:
    return f"[[{table}]] #{k}"


def fmt_value(value) -> str:
    if isinstance(value, str):
        return repr(value)
    return repr(value) if not isinstance(value, (list, dict)) else str(value)


def read_numbers(ctx, where, key, value, count: int | None = 3) -> np.ndarray:
    ok = isinstance(value, list) and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                         for x in value)
    if ok and count is not None and len(value) != count:
        ok = False
    if ok and not all(math.isfinite(float(x)) for x in value):
        ok = False
    if not ok:
        what = f"{count} numbers" if count else "numbers"
        raise ctx.error(where, f"expected {key!r} as {what}, found {fmt_value(value)}")
    return np.asarray(value, dtype=float)


def read_number(ctx, where, key, value, *, low: float | None = None, positive=False,
                high: float | None = None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not math.isfinite(float(value)):
        raise ctx.error(where, f"expected {key!r} as a number, found {fmt_value(value)}")
    x = float(value)
    if positive and not x > 0:
        above = f" and <= {high:g}" if high is not None else ""
        raise ctx.error(where, f"expected {key!r} > 0{above}, found {fmt_value(value)}")
    if low is not None and x < low:
        raise ctx.error(where, f"expected {key!r} >= {low:g}, found {fmt_value(value)}")
    if high is not None and x > high:
        below = f"> 0 and <= {high:g}" if positive else f"<= {high:g}"
        raise ctx.error(where, f"expected {key!r} {below}, found {fmt_value(value)}")
    return x


def read_maintenance_factor(ctx, where, value) -> float:
    """MF: a finite number in (0, 1] (depreciation only ever lowers the light)."""
    return read_number(ctx, where, "maintenance_factor", value, positive=True, high=1.0)


def read_flag(ctx, where: str, table: dict, key: str, default: bool) -> bool:
    """``table[key]`` (``default`` when absent) as true or false, or a positioned error."""
    value = table.get(key, default)
    if not isinstance(value, bool):
        raise ctx.error(where, f"expected {key!r} as true or false, found {fmt_value(value)}")
    return value


def read_string(ctx, where, key, value) -> str:
    if not isinstance(value, str) or not value:
        raise ctx.error(where, f"expected {key!r} as a non-empty string, found "
                               f"{fmt_value(value)}")
    return value


#: The keys of an ``array = { count = [nx, ny], spacing = [dx, dy] }``.
ARRAY_KEYS = {"count", "spacing"}


def read_array(ctx, where: str, arr) -> tuple[list[int], np.ndarray]:
    """``array = { count = [nx, ny], spacing = [dx, dy] }``: the counts and spacings (m)."""
    check_keys(ctx, f"{where} array", arr, ARRAY_KEYS, ("count", "spacing"))
    cnt = arr["count"]
    if not (isinstance(cnt, list) and len(cnt) == 2 and all(
            isinstance(c, int) and not isinstance(c, bool) and c >= 1 for c in cnt)):
        raise ctx.error(where, f"expected 'array.count' as 2 integers >= 1, found "
                               f"{fmt_value(cnt)}")
    return cnt, read_numbers(ctx, where, "array.spacing", arr["spacing"], count=2)


def grid_offsets(count, spacing) -> list[np.ndarray]:
    """The offsets of an array's copies along +x and +y, x fastest."""
    return [np.array([i * spacing[0], j * spacing[1], 0.0]) for j in range(count[1])
            for i in range(count[0])]


def check_keys(ctx, where, table: dict, allowed: set[str], required: tuple = ()):
    if not isinstance(table, dict):
        raise ctx.error(where, f"expected a table, found {fmt_value(table)}")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ctx.error(where, f"unknown key {unknown[0]!r} (valid: {', '.join(sorted(allowed))})")
    for key in required:
        if key not in table:
            raise ctx.error(where, f"missing {key!r}")


def _scene_path(ctx, where, base: Path | None, name: str, allow_paths, what: str) -> Path:
    """The file ``name`` a scene table names, confined to the scene's folder."""
    try:
        return confined_path(name, base, allow_paths, what=what, named_in="the scene file")
    except InputError as exc:
        raise ctx.error(where, str(exc)) from None


class SceneFiles:
    """Where a scene's files may come from, and the distributions read so far (each once)."""

    def __init__(self, base: Path, allow_paths, reader):
        self.base = base
        self.allow_paths = allow_paths
        self.check_files = reader is None  # a caller's reader may take names that are no files
        self.reader = partial(read, allow_paths=allow_paths) if reader is None else reader
        self.dists: dict[Path, Distribution] = {}

    def path(self, ctx, where: str, name: str, what: str) -> Path:
        return _scene_path(ctx, where, self.base, name, self.allow_paths, what)


def table_list(ctx, doc: dict, key: str) -> list:
    value = doc.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise ctx.error("", f"expected [[{key}]] tables, found {key} = {fmt_value(value)}")
    return value


def read_distribution(ctx, where: str, name: str, files: SceneFiles, read_files: list,
                      key: str = "file") -> Distribution:
    """The distribution of the luminaire file ``name`` a table's ``key`` names, read once
    per file (confined to the scene's folder); a file read is appended to ``read_files``."""
    path = files.path(ctx, where, read_string(ctx, where, key, name), "the luminaire file")
    if path in files.dists:
        return files.dists[path]
    if files.check_files and not path.is_file():
        raise ctx.error(where, f"luminaire file {name!r} not found")
    try:
        dist = files.reader(path)
    except FileNotFoundError:
        raise ctx.error(where, f"luminaire file {name!r} not found") from None
    except OSError as exc:
        raise ctx.error(where, f"cannot read {name!r}: {exc.strerror or exc}") from None
    except LuxkitError as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ctx.error(where, f"cannot read {name!r}: {first}") from None
    files.dists[path] = dist
    read_files.append(path)
    return dist


class TableReader:
    """The scene file's checked readers, for a :class:`ParseHook`: every error is an
    InputError naming the scene file and the table (``scene.toml: [[escape_route]] #2:
    expected 'width' > 0, found -1``); files are confined to the scene's folder."""

    def __init__(self, ctx: Ctx, files: SceneFiles, read_files: list):
        self._ctx, self._files, self._read = ctx, files, read_files

    @property
    def source(self) -> str:
        """The scene file's name, as errors name it."""
        return self._ctx.source

    @property
    def reads_files(self) -> bool:
        """True when luminaire files are read from disk (no caller's ``reader``)."""
        return self._files.check_files

    def error(self, where: str, message: str) -> InputError:
        """An InputError naming the scene file and the table ``where``."""
        return self._ctx.error(where, message)

    def number(self, where: str, key: str, value, **bounds) -> float:
        """A finite number; ``low``, ``high`` and ``positive`` as :func:`read_number`."""
        return read_number(self._ctx, where, key, value, **bounds)

    def numbers(self, where: str, key: str, value, count: int | None = 3):
        """A list of ``count`` finite numbers (any length when None)."""
        return read_numbers(self._ctx, where, key, value, count)

    def string(self, where: str, key: str, value) -> str:
        """A non-empty string."""
        return read_string(self._ctx, where, key, value)

    def keys(self, where: str, table, allowed: set, required: tuple = ()) -> None:
        """Refuse a key of ``table`` not in ``allowed`` and a missing ``required`` one."""
        check_keys(self._ctx, where, table, allowed, required)

    def tables(self, doc: dict, key: str) -> list:
        """The ``[[key]]`` tables of ``doc`` (none: an empty list)."""
        return table_list(self._ctx, doc, key)

    def path(self, where: str, name: str, what: str) -> Path:
        """The file ``name`` confined to the scene's folder (or ``allow_paths``)."""
        return self._files.path(self._ctx, where, name, what)

    def distribution(self, where: str, name: str, key: str = "file") -> Distribution:
        """The luminaire file ``name`` (read once, listed among the scene's files)."""
        return read_distribution(self._ctx, where, name, self._files, self._read, key)

    def note_file(self, path: Path) -> None:
        """List a file the hook read itself among the scene's input files."""
        self._read.append(path)


@dataclass(frozen=True)
class ParseHook:
    """Tables of a domain package in the scene file (e.g. :mod:`luxkit.emergency`'s
    ``[[escape_route]]``): the scene accepts them only when a hook is given.

    ``tables``: the top-level keys the hook reads (any TOML value); ``luminaire_keys``:
    the keys it reads in ``[[luminaire]]`` tables; ``read(reader, values, luminaires,
    scene)`` runs after the scene is parsed, with a :class:`TableReader`, the values of
    its top-level keys that are present (by key), and ``(where, table, entry)`` for every
    ``[[luminaire]]`` table (its :class:`~luxkit.scene.LuminaireEntry`); it keeps what it
    reads in ``scene.extensions``. ``table_keys``: the keys each of its tables accepts, by
    table (as :data:`luxkit.scene.parse.SCENE_KEYS`), for the documentation's key tables.
    """

    name: str
    tables: tuple[str, ...]
    luminaire_keys: frozenset[str]
    read: Callable[[TableReader, dict[str, Any], list, Any], None]
    table_keys: dict[str, frozenset[str]] = field(default_factory=dict)

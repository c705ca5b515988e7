"""Reading the user's files: regular files only, size-capped, and confined to allowed folders.

Every file luxkit reads (photometric files, TILT files, spectra, point lists,
scene files, meshes) goes through :func:`read_input_bytes`:

- only a regular file is read: a folder, FIFO, device or socket is refused
  before it is opened (``os.stat``), the file is opened non-blocking so a FIFO
  swapped in meanwhile cannot block, and the open file is checked again
  (``os.fstat``);
- at most ``max_bytes + 1`` bytes are ever read, so a growing or endless file
  cannot fill memory; a file over the cap is an :class:`~luxkit.InputError`.

The default cap is :data:`MAX_INPUT_BYTES` (64 MB) for text inputs and
:data:`MAX_MESH_BYTES` (1 GB) for meshes, which are binary and legitimately
large; the environment variables ``LUXKIT_MAX_INPUT_MB`` and
``LUXKIT_MAX_MESH_MB`` (megabytes, 2**20 bytes) replace them, and a
``max_bytes=`` argument replaces both.

A file named *inside* another file (``TILT=<file>`` in an IES file, ``file =``
in a scene) goes through :func:`confined_path` first: it is resolved relative
to the naming file's folder and, after resolving ``..`` and symbolic links,
must lie inside that folder unless the user allows more with ``allow_paths``:

- ``None`` or ``False`` (default): that folder only;
- ``True``: anywhere;
- a folder or an iterable of folders: that folder and these (and their subfolders).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Iterable, Union

from .errors import EXCERPT_CHARS, InputError, quote

__all__ = ["MAX_INPUT_BYTES", "MAX_MESH_BYTES", "max_input_bytes", "read_input_bytes",
           "read_stream_bytes", "require_regular_file", "confined_path", "AllowPaths"]

#: Default cap on a text input (photometric, TILT, SPD, points, scene file), bytes.
MAX_INPUT_BYTES = 64 * 2 ** 20
#: Default cap on a mesh file, bytes.
MAX_MESH_BYTES = 2 ** 30

_ENV = {"input": ("LUXKIT_MAX_INPUT_MB", "MAX_INPUT_BYTES"),
        "mesh": ("LUXKIT_MAX_MESH_MB", "MAX_MESH_BYTES")}

#: What ``allow_paths`` accepts (see the module docstring).
AllowPaths = Union[None, bool, str, os.PathLike, Iterable[Union[str, os.PathLike]]]

_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISSOCK, "a socket"))


def max_input_bytes(kind: str = "input") -> int:
    """The size cap in bytes for ``kind`` ``"input"`` or ``"mesh"``.

    ``LUXKIT_MAX_INPUT_MB`` / ``LUXKIT_MAX_MESH_MB`` if set, else
    :data:`MAX_INPUT_BYTES` / :data:`MAX_MESH_BYTES`.

    >>> max_input_bytes() == MAX_INPUT_BYTES or "LUXKIT_MAX_INPUT_MB" in os.environ
    True
    """
    env, constant = _ENV[kind]
    text = os.environ.get(env, "").strip()
    if not text:
        return int(globals()[constant])
    try:
        mb = float(text)
    except ValueError:
        mb = float("nan")
    if not mb > 0 or mb == float("inf"):
        raise InputError(f"{env}: expected a size in MB > 0, found {text!r}")
    return int(mb * 2 ** 20)


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _size_text(n: int) -> str:
    return f"{round(n / 2 ** 20, 1):g} MB" if n >= 2 ** 20 else f"{n} bytes"


def _too_big(p: Path, what: str, found: str, cap: int, kind: str) -> InputError:
    return InputError(f"{p}: expected {what} of at most {_size_text(cap)}, found {found} "
                      f"(the limit is set by the environment variable {_ENV[kind][0]}, in MB)")


def _os_error(p: Path, exc: OSError) -> InputError:
    if isinstance(exc, FileNotFoundError):
        return InputError(f"{p}: no such file")
    if isinstance(exc, NotADirectoryError):
        return InputError(f"{p}: no such file (a part of the path is not a folder)")
    return InputError(f"{p}: cannot read ({exc.strerror or exc})")


def require_regular_file(path: str | os.PathLike, *, what: str = "an input file") -> Path:
    """``path`` if it names a regular file, else an InputError saying what it is instead.

    >>> require_regular_file("/dev/null", what="a photometric file")
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: /dev/null: expected a photometric file (a regular file), found a character device
    """
    p = Path(path)
    try:
        mode = os.stat(p).st_mode
    except OSError as exc:
        raise _os_error(p, exc) from None
    if not stat.S_ISREG(mode):
        raise InputError(f"{p}: expected {what} (a regular file), found {_kind(mode)}")
    return p


def read_input_bytes(path: str | os.PathLike, *, what: str = "an input file",
                     max_bytes: int | None = None, kind: str = "input") -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` of them.

    Parameters
    ----------
    path : path
    what : str
        What the file should be, for messages (``"a photometric file"``).
    max_bytes : int, optional
        Cap in bytes (default :func:`max_input_bytes` of ``kind``).
    kind : {"input", "mesh"}
        Which default cap applies.

    Returns
    -------
    bytes

    Raises
    ------
    InputError
        Missing or unreadable file, not a regular file, or larger than the cap.

    Examples
    --------
    >>> read_input_bytes("/dev/zero", what="a photometric file")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: /dev/zero: expected a photometric file (a regular file), found a ...
    """
    p = path if isinstance(path, Path) else Path(path)
    cap = max_input_bytes(kind) if max_bytes is None else int(max_bytes)
    try:
        st = os.stat(p)
    except OSError as exc:
        raise _os_error(p, exc) from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{p}: expected {what} (a regular file), found {_kind(st.st_mode)}")
    if st.st_size > cap:
        raise _too_big(p, what, _size_text(st.st_size), cap, kind)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0) \
        | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(p, flags)
    except OSError as exc:
        raise _os_error(p, exc) from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):  # replaced between stat and open
            raise InputError(f"{p}: expected {what} (a regular file), found "
                             f"{_kind(st.st_mode)}")
        return _read_capped(lambda n: os.read(fd, n), p, what, cap, kind)
    finally:
        os.close(fd)


def read_stream_bytes(stream, *, name: str = "<stdin>", what: str = "an input file",
                      max_bytes: int | None = None, kind: str = "input") -> bytes:
    """The bytes of an open binary stream (``sys.stdin.buffer``), capped as files are.

    Parameters
    ----------
    stream : binary file object
        Read to its end, never more than ``max_bytes + 1`` bytes.
    name : str
        The stream's name in messages.
    what, max_bytes, kind
        As for :func:`read_input_bytes`.

    Raises
    ------
    InputError
        More than the cap, or the stream cannot be read.

    Examples
    --------
    >>> import io
    >>> read_stream_bytes(io.BytesIO(b"IESNA:LM-63-2002"))
    b'IESNA:LM-63-2002'
    >>> read_stream_bytes(io.BytesIO(b"x" * 11), max_bytes=10)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: <stdin>: expected an input file of at most 10 bytes, found more ...
    """
    cap = max_input_bytes(kind) if max_bytes is None else int(max_bytes)
    return _read_capped(stream.read, Path(name), what, cap, kind)


def _read_capped(read, p: Path, what: str, cap: int, kind: str) -> bytes:
    """Read with ``read(n)`` to the end, but never more than ``cap + 1`` bytes."""
    chunks: list[bytes] = []
    total = 0
    while total <= cap:
        try:
            chunk = read(min(cap + 1 - total, 1 << 20))
        except OSError as exc:
            raise _os_error(p, exc) from None
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)
        total += len(chunk)
    raise _too_big(p, what, f"more than {_size_text(cap)}", cap, kind)


def _allowed_roots(allow_paths: AllowPaths) -> list[Path] | None:
    """Resolved extra folders, or None for "anywhere"."""
    if allow_paths is True:
        return None
    if allow_paths is None or allow_paths is False:
        return []
    if isinstance(allow_paths, (str, os.PathLike)):
        allow_paths = [allow_paths]
    return [Path(os.path.realpath(a)) for a in allow_paths]


def confined_path(name: str, base_dir: str | os.PathLike | None, allow_paths: AllowPaths = None,
                  *, what: str = "the file", named_in: str = "the naming file") -> Path:
    """The path a file refers to by ``name``, if it may be read.

    ``name`` is resolved relative to ``base_dir`` (the naming file's folder;
    relative to the current folder if None). With symbolic links and ``..``
    resolved it must lie inside ``base_dir`` or a folder of ``allow_paths``;
    ``allow_paths=True`` allows anywhere. With ``base_dir=None`` only
    ``allow_paths`` can allow a file.

    Raises
    ------
    InputError
        The path leaves the allowed folders; the file is not opened.

    Examples
    --------
    >>> confined_path("/etc/passwd", "/tmp", what="the tilt file", named_in="the IES file")
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: the tilt file '/etc/passwd' is outside the IES file's folder ...
    >>> str(confined_path("/etc/passwd", "/tmp", True))
    '/etc/passwd'
    """
    if "\x00" in str(name):  # os.path.realpath raises ValueError on it
        raise InputError(f"{what} {quote(str(name), EXCERPT_CHARS)} holds a NUL character: "
                         "no file has that name")
    base = Path(base_dir) if base_dir is not None else Path(".")
    target = Path(os.path.realpath(base / name))
    roots = _allowed_roots(allow_paths)
    if roots is None:
        return target
    if base_dir is not None:
        roots.insert(0, Path(os.path.realpath(base)))
    if any(target == r or r in target.parents for r in roots):
        return target
    where = (f"outside {named_in}'s folder {os.path.realpath(base)}" if base_dir is not None
             else f"not in an allowed folder ({named_in} was given as text, without base_dir)")
    raise InputError(f"{what} {quote(name, EXCERPT_CHARS)} is {where}; allow it with "
                     "allow_paths=")

"""Safe output files, shared by every writer (photometric files, pictures, meshes, CSV).

- :func:`atomic_output` writes to a temporary file in the target folder and
  renames it over the target only when complete (:func:`os.replace`), so a
  failure or a kill never leaves a partial file. It looks at the target first:
  it never replaces a device, FIFO, socket, folder or symbolic link, keeps an
  existing file's permission bits, and replaces a read-only file only with
  ``force=True`` (``--force``).
- Temporary files are named ``.NAME.XXXXXXXX.luxkit-tmp``: hidden, and with a
  suffix no reader takes, so a batch never reads a killed run's leftovers.
  :func:`remove_stale_temps` deletes the leftovers of dead writers.
- :func:`output_conflicts` / :func:`check_outputs`: no output of a run may be
  one of its inputs, or the same file as another of its outputs.
"""

from __future__ import annotations

import errno
import os
import re
import stat
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Iterable, Iterator, NamedTuple, Sequence

from .errors import InputError

try:  # POSIX; elsewhere stale temporary files are recognised by age alone
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

__all__ = ["atomic_output", "write_atomic", "check_target", "same_file", "output_conflicts",
           "check_outputs", "Conflict", "is_temp_name",
           "remove_stale_temps", "TEMP_SUFFIX"]

#: Suffix of luxkit's temporary files (no reader takes it).
TEMP_SUFFIX = ".luxkit-tmp"
#: ``.NAME.XXXXXXXX.luxkit-tmp`` as made by :func:`tempfile.mkstemp`.
_TEMP_RE = re.compile(r"\..+\.[a-z0-9_]{8}" + re.escape(TEMP_SUFFIX), re.DOTALL)
_NAME_BYTES = 200  # room for the rest of the temporary name within NAME_MAX (255)
#: A temporary file younger than this is never removed (its writer may not hold
#: its lock yet).
TEMP_GRACE_S = 10.0
#: Where file locks do not work, a temporary file untouched for this long is stale.
TEMP_UNLOCKED_MAX_AGE_S = 3600.0

_NOT_REGULAR = ((stat.S_ISDIR, "a folder"), (stat.S_ISCHR, "a character device"),
                (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                (stat.S_ISSOCK, "a socket"))


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _is_read_only(path: Path, st: os.stat_result) -> bool:
    # no write bit at all counts even for root, who may write anything
    return not st.st_mode & 0o222 or not os.access(path, os.W_OK)


def check_target(path: str | os.PathLike, *, force: bool = False) -> int:
    """Check that ``path`` may be written; return the permission bits it will get.

    A new name gets 0666 less the umask; an existing regular file keeps its
    permission bits. Raises :class:`~luxkit.errors.InputError` if ``path`` is a
    symbolic link (never replaced, never written through: name the file it
    points to), not a regular file (folder, device, FIFO, socket), or read-only
    (no write permission bit, or not writable by this user) and ``force`` is
    False.

    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "a.ies"
    >>> _ = f.write_text("x"); f.chmod(0o600)
    >>> oct(check_target(f))
    '0o600'
    >>> f.chmod(0o444)
    >>> check_target(f)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: ...a.ies: refusing to replace a read-only file (make it writable, ...)
    """
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return 0o666 & ~_umask()
    if stat.S_ISLNK(st.st_mode):
        raise InputError(f"{path}: is a symbolic link; luxkit never replaces a link or writes "
                         "through one: give the path of the file it points to")
    for test, kind in _NOT_REGULAR:
        if test(st.st_mode):
            raise InputError(f"{path}: is {kind}, not a regular file; luxkit writes only "
                             "regular files")
    if not force and _is_read_only(path, st):
        raise InputError(f"{path}: refusing to replace a read-only file (make it writable, "
                         "or use force=True)")
    return stat.S_IMODE(st.st_mode) & 0o777


def _temp_prefix(name: str) -> str:
    return "." + os.fsdecode(os.fsencode(name)[:_NAME_BYTES]) + "."


def is_temp_name(name: str | os.PathLike) -> bool:
    """True if a file name is one of luxkit's temporary files.

    >>> is_temp_name(".lamp.ldt.a1b2c3d4.luxkit-tmp"), is_temp_name("lamp.ldt")
    (True, False)
    """
    return _TEMP_RE.fullmatch(Path(name).name) is not None


def _lock(fd: int) -> None:
    """Hold an exclusive lock on our temporary file while writing (released at exit,
    even on SIGKILL), so :func:`remove_stale_temps` can tell a live writer's file."""
    if fcntl is not None:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            pass  # no locks on this filesystem: the file is judged by age


def _fsync(path: str | os.PathLike, *, folder: bool = False) -> None:
    flags = os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if folder else 0)
    try:
        fd = os.open(path, flags)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:  # some filesystems cannot fsync a folder
        pass
    finally:
        os.close(fd)


def _unlink_quietly(path: str | os.PathLike) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass


@contextmanager
def atomic_output(path: str | os.PathLike, *, force: bool = False) -> Iterator[str]:
    """Yield a temporary path next to ``path``; rename it over ``path`` on success.

    The target is checked first and again just before the rename
    (:func:`check_target`): a symbolic link, device, FIFO, socket or folder is
    refused, never replaced or written through; a read-only file is replaced
    only with ``force=True``. The new file gets the old file's permission bits
    (a new name: 0666 less the umask), its data and the folder entry are
    fsync'ed. The temporary file (``.NAME.XXXXXXXX.luxkit-tmp``, locked while
    in use) is removed on any exception, and ``path`` is left as it was.

    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out.txt"
    >>> with atomic_output(target) as tmp:
    ...     _ = pathlib.Path(tmp).write_text("done")
    >>> target.read_text()
    'done'
    """
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"{path}: the folder {folder} does not exist")
    check_target(path, force=force)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=_temp_prefix(path.name), suffix=TEMP_SUFFIX)
    try:
        _lock(fd)
        yield tmp
        mode = check_target(path, force=force)  # it may have changed while we wrote
        os.chmod(tmp, mode)
        _fsync(tmp)
        os.replace(tmp, path)
    except BaseException:
        _unlink_quietly(tmp)
        raise
    finally:
        os.close(fd)
    _fsync(folder, folder=True)


def write_atomic(path: str | os.PathLike, data: bytes | str, *, force: bool = False) -> Path:
    """Write bytes (or UTF-8 text, line ends as given) to ``path`` with :func:`atomic_output`."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    with atomic_output(path, force=force) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(raw)
    return Path(path)


def _is_stale(path: Path, now: float) -> bool:
    """True if no live process writes the temporary file ``path``."""
    try:
        st = os.lstat(path)
    except OSError:
        return False
    age_s = now - st.st_mtime
    if not stat.S_ISREG(st.st_mode) or age_s < TEMP_GRACE_S:
        return False
    if fcntl is None:
        return age_s > TEMP_UNLOCKED_MAX_AGE_S
    try:
        fd = os.open(path, os.O_RDWR | getattr(os, "O_NOFOLLOW", 0) | os.O_NONBLOCK)
    except OSError:
        return False  # not ours to judge (another user's, or gone)
    try:
        if os.fstat(fd).st_ino != st.st_ino:
            return False
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                return False  # its writer is alive
            return age_s > TEMP_UNLOCKED_MAX_AGE_S  # no locks on this filesystem
        return True
    finally:
        os.close(fd)


def remove_stale_temps(folder: str | os.PathLike) -> list[Path]:
    """Delete the temporary files that dead luxkit writers left in ``folder``.

    Only names of luxkit's own pattern (``.NAME.XXXXXXXX.luxkit-tmp``, see
    :func:`is_temp_name`) are considered. A writer holds an exclusive
    :func:`fcntl.flock` lock on its temporary file until the rename, and the
    kernel releases it when the process ends in any way (``kill -9``
    included), so a file that is older than ``TEMP_GRACE_S`` (10 s) and whose
    lock can be taken is stale; a live writer's file is kept however old.
    Where locks do not work, a file untouched for ``TEMP_UNLOCKED_MAX_AGE_S``
    (1 h) is stale. Returns the files removed.

    >>> import tempfile, pathlib, os
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> left = d / ".lamp.ldt.a1b2c3d4.luxkit-tmp"
    >>> _ = left.write_text("partial"); os.utime(left, (0, 0))
    >>> [p.name for p in remove_stale_temps(d)]
    ['.lamp.ldt.a1b2c3d4.luxkit-tmp']
    """
    now = time.time()
    removed: list[Path] = []
    try:
        names = sorted(e.name for e in os.scandir(os.fspath(folder)))
    except OSError:
        return removed
    for name in names:
        p = Path(folder) / name
        if is_temp_name(name) and _is_stale(p, now):
            try:
                os.unlink(p)
            except OSError:
                continue
            removed.append(p)
    return removed


# -- outputs against inputs ---------------------------------------------------------------

def _identity(path: str | os.PathLike) -> set:
    """Keys that two paths naming the same file share: the resolved path, and the
    device and inode of an existing file (hard links, case-insensitive folders)."""
    p = Path(path)
    keys: set = {os.path.normcase(str(p.resolve()))}
    try:
        st = os.stat(p)
    except (OSError, ValueError):
        return keys
    keys.add((st.st_dev, st.st_ino))
    return keys


def same_file(a: str | os.PathLike, b: str | os.PathLike) -> bool:
    """True if two paths name the same existing file (or resolve to the same path)."""
    return bool(_identity(a) & _identity(b))


class Conflict(NamedTuple):
    """Why an output may not be written (see :func:`output_conflicts`)."""

    #: index of the output in the list given
    index: int  # type: ignore[assignment]  # (shadows tuple.index, on purpose)
    #: the input it is the same file as, or None
    input: Path | None
    #: index of another output that is the same file, or None
    other: int | None


def output_conflicts(outputs: Sequence[str | os.PathLike],
                     inputs: Iterable[str | os.PathLike]) -> list[Conflict]:
    """The outputs that are one of ``inputs``, or the same file as another output.

    Each output appears at most once (an input conflict first); for a file that
    two or more outputs name, each of them is listed with another's index.

    >>> found = output_conflicts(["a.csv", "b.csv", "./a.csv", "in.toml"], ["in.toml"])
    >>> [(c.index, c.other, c.input and str(c.input)) for c in found]
    [(0, 2, None), (2, 0, None), (3, None, 'in.toml')]
    """
    owner: dict = {}
    for p in inputs:
        for key in _identity(p):
            owner.setdefault(key, Path(p))
    ids = [_identity(o) for o in outputs]
    users: dict = {}
    for i, keys in enumerate(ids):
        for key in keys:
            users.setdefault(key, []).append(i)
    found = []
    for i, keys in enumerate(ids):
        hit = next((owner[k] for k in sorted(keys, key=str) if k in owner), None)
        others = sorted({j for k in keys for j in users[k] if j != i})
        if hit is not None or others:
            found.append(Conflict(i, hit, None if hit is not None else others[0]))
    return found


def check_outputs(outputs: Sequence[str | os.PathLike], inputs: Iterable[str | os.PathLike],
                  *, force: bool = False) -> None:
    """Raise InputError unless every output may be written before a run starts.

    No output may be one of ``inputs`` (never overwritten, ``force`` or not)
    or the same file as another output, and each must pass
    :func:`check_target`.

    >>> check_outputs(["x.csv", "x.csv"], [])
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: x.csv: two outputs of one run are the same file (x.csv and x.csv)
    """
    outputs = list(outputs)
    for c in output_conflicts(outputs, inputs):
        out = outputs[c.index]
        if c.input is not None:
            raise InputError(f"{out}: refusing to overwrite the input file {c.input}")
        assert c.other is not None
        raise InputError(f"{out}: two outputs of one run are the same file "
                         f"({outputs[min(c.index, c.other)]} and "
                         f"{outputs[max(c.index, c.other)]})")
    for out in outputs:
        check_target(out, force=force)


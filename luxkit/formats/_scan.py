"""A compiled scanner for the free-format number stream (the bulk reader's fast path).

:func:`leading_numbers` reads the tokens of an ASCII block from the first one on
and stops at the first token that is not a number of a photometric file, the
grammar of :func:`luxkit.formats._tokens.parse_number`::

    [+-]? (digits [. digits?] | . digits) ([eE] [+-]? digits)?

and finite. Separators are the ASCII whitespace that ``str.split`` knows
(space, TAB, LF, VT, FF, CR and FS/GS/RS/US) and, unless ``decimal_comma`` is
set, commas; with ``decimal_comma`` a comma is a decimal point. The values are
the correctly rounded doubles of the tokens, bit for bit what ``float()`` gives:
a token whose digits fit below 2**53 with a power of ten up to 22 is converted
exactly in the kernel (m * 10**e or m / 10**-e of two exact doubles rounds
once, Clinger's fast path); any other token (17 significant digits, as Python
writes a float, are more than 2**53) is handed back and converted by numpy,
which rounds as ``float()`` does.

The kernel is compiled with numba, whose start-up (the import and the kernel's
load from the disk cache, 0.7-1.4 s) is worth paying only for bulk reading. So
the stream uses it (:func:`kernel_wanted`) when numba is already loaded in the
process (:func:`luxkit._jit.numba_loaded`), or once the process has converted
:data:`AUTO_LOAD_BYTES` of number blocks with numpy: by then numpy has spent
about as long on them as the start-up takes (numpy ~45 ns a byte, the kernel
~3), so a loop over files reaches the kernel's speed without the caller doing
anything and never loses more than one start-up to it; a single ``luxkit info``
reads with numpy and never imports numba. Both give the same floats
(tests/test_scan.py).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _jit

_POW10 = np.array([10.0 ** k for k in range(23)])
_MANTISSA_CAP = 10 ** 17  # m * 10 + 9 stays below 2**63
_EXACT = 2 ** 53  # integers up to this are exact doubles
_SLOW_BATCH = 4096  # tokens the kernel hands back at a time
_KERNEL: Any = None

#: Bytes of number blocks a process converts with numpy before it loads the compiled
#: scanner itself (about 16 MB: numpy's time on them ~ the scanner's start-up)
AUTO_LOAD_BYTES = 16_000_000
#: The same when the kernel is not in the disk cache yet (compiling takes 10-20 s)
AUTO_COMPILE_BYTES = 320_000_000
_numpy_bytes = 0  # number-block bytes converted with numpy so far in this process
_auto_limit: int | None = None  # AUTO_LOAD_BYTES or AUTO_COMPILE_BYTES, once looked up


def kernel_wanted(n_bytes: int) -> bool:
    """True when the next number block (``n_bytes`` long) is for the compiled scanner.

    Always once numba is loaded; before that, numpy reads the blocks until
    :data:`AUTO_LOAD_BYTES` (:data:`AUTO_COMPILE_BYTES` while the kernel is not
    compiled yet) have been read with it, this block included, and then numba is
    loaded. Where numba cannot be imported, numpy reads everything.

    >>> kernel_wanted(10) in (True, False)
    True
    """
    global _numpy_bytes, _auto_limit
    if _jit.numba_loaded():
        return True
    _numpy_bytes += n_bytes
    if _numpy_bytes < AUTO_LOAD_BYTES:
        return False
    if _auto_limit is None:
        _auto_limit = AUTO_LOAD_BYTES if _jit.is_compiled(__file__) else AUTO_COMPILE_BYTES
    if _numpy_bytes < _auto_limit:
        return False
    try:
        _jit.load_numba()
    except ImportError:  # pragma: no cover - numba is a dependency
        _auto_limit = 1 << 62
        return False
    return True


def _separators(decimal_comma: bool) -> np.ndarray:
    """bool[256]: the bytes that separate tokens."""
    table = np.zeros(256, np.bool_)
    table[[9, 10, 11, 12, 13, 28, 29, 30, 31, 32]] = True
    table[44] = not decimal_comma
    return table


_SEPARATORS_POINT = _separators(False)
_SEPARATORS_COMMA = _separators(True)


def _scan(buf: np.ndarray, i: int, count: int, decimal_comma: bool, values: np.ndarray,
          slow: np.ndarray) -> tuple[int, int, int, bool]:
    """Scan ``buf`` (uint8) from offset ``i``, the ``count`` numbers before it read;
    returns (count, offset, n_slow, done).

    ``values[:count]`` holds the numbers of the leading number tokens except the
    ``n_slow`` tokens numbered ``slow[0, :n_slow]`` (bytes ``slow[1]`` to ``slow[2]``),
    which the caller converts. ``done``: the offset is that of the first token that is
    not a number (``len(buf)`` if there is none); otherwise ``slow`` is full and the
    scan goes on from the offset. (The module's tables are constants of the kernel.)
    """
    separator = _SEPARATORS_COMMA if decimal_comma else _SEPARATORS_POINT
    pow10 = _POW10
    n = buf.shape[0]
    n_slow = 0
    while True:
        while i < n and separator[buf[i]]:
            i += 1
        if i >= n:
            return count, n, n_slow, True
        start = i
        negative = False
        if buf[i] == 43 or buf[i] == 45:
            negative = buf[i] == 45
            i += 1
        mantissa = 0
        digits = 0
        exponent = 0
        exact = True
        while i < n and 48 <= buf[i] <= 57:
            if mantissa < _MANTISSA_CAP:
                mantissa = mantissa * 10 + (buf[i] - 48)
            else:
                exact = False
            digits += 1
            i += 1
        if i < n and (buf[i] == 46 or (decimal_comma and buf[i] == 44)):
            i += 1
            while i < n and 48 <= buf[i] <= 57:
                if mantissa < _MANTISSA_CAP:
                    mantissa = mantissa * 10 + (buf[i] - 48)
                    exponent -= 1
                else:
                    exact = False
                digits += 1
                i += 1
        if digits == 0:
            return count, start, n_slow, True
        if i < n and (buf[i] == 101 or buf[i] == 69):
            i += 1
            exp_negative = False
            if i < n and (buf[i] == 43 or buf[i] == 45):
                exp_negative = buf[i] == 45
                i += 1
            exp_digits = 0
            exp_value = 0
            while i < n and 48 <= buf[i] <= 57:
                if exp_value < 100000:
                    exp_value = exp_value * 10 + (buf[i] - 48)
                exp_digits += 1
                i += 1
            if exp_digits == 0:
                return count, start, n_slow, True
            exponent += -exp_value if exp_negative else exp_value
        if i < n and not separator[buf[i]]:
            return count, start, n_slow, True
        if exact and mantissa <= _EXACT and -22 <= exponent <= 22:
            value = float(mantissa)
            value = value * pow10[exponent] if exponent >= 0 else value / pow10[-exponent]
            values[count] = -value if negative else value
        else:
            slow[0, n_slow] = count
            slow[1, n_slow] = start
            slow[2, n_slow] = i
            n_slow += 1
            values[count] = 0.0
        count += 1
        if n_slow == slow.shape[1]:
            return count, i, n_slow, False


def _kernel() -> Any:
    global _KERNEL
    if _KERNEL is None:
        _KERNEL = _jit.njit(_scan)
    return _KERNEL


def leading_numbers(block: bytes, decimal_comma: bool) -> tuple[np.ndarray, int]:
    """The floats of the leading number tokens of the ASCII ``block`` and the byte offset
    of the first token that is not one (``len(block)`` if all are).

    >>> import numba  # the kernel is for processes that have numba loaded
    >>> values, tail = leading_numbers(b"1 2.5, -3e2 END", decimal_comma=False)
    >>> values.tolist(), tail
    ([1.0, 2.5, -300.0], 12)
    >>> leading_numbers(b"0,5\\n12", decimal_comma=True)[0].tolist()
    [0.5, 12.0]
    """
    buf = np.frombuffer(block, np.uint8)
    values = np.empty(len(buf) // 2 + 1)  # room for the most tokens the block can hold
    slow = np.empty((3, _SLOW_BATCH), np.int64)  # index, start, stop of tokens for numpy
    count, offset, done = 0, 0, False
    while not done:
        count, offset, n_slow, done = _kernel()(buf, offset, count, decimal_comma, values, slow)
        if n_slow:
            cut = _convert_slow(block, decimal_comma, values, slow[:, :n_slow])
            if cut is not None:  # '1e999': not a number a photometric file can mean
                count, offset = cut
                break
    return values[:count].copy(), int(offset)


def _convert_slow(block: bytes, decimal_comma: bool, values: np.ndarray,
                  slow: np.ndarray) -> tuple[int, int] | None:
    """Put the values of the tokens the kernel handed back into ``values``; (count, offset)
    of the first one that is not finite, if any (the numbers end there)."""
    index, starts, stops = slow
    tokens = [block[a:b] for a, b in zip(starts.tolist(), stops.tolist())]
    if decimal_comma:
        tokens = [t.replace(b",", b".") for t in tokens]
    # the tokens are numbers by the grammar, so numpy converts them as float() does
    converted = np.array(tokens, dtype=np.float64)
    finite = np.isfinite(converted)
    first = None if finite.all() else int(np.argmin(finite))
    values[index[:first]] = converted[:first]
    return None if first is None else (int(index[first]), int(starts[first]))

"""The one token reader every file format shares.

It decodes the bytes, splits the text into lines (CR, LF, CRLF and mixtures),
and hands the parsers two kinds of access:

- positional lines (:meth:`TextReader.next_line`, :meth:`TextReader.line_number`),
  as EULUMDAT and the IES header need;
- a free-format stream of numbers (:meth:`TextReader.numbers`) that ignores line
  structure, as the IES data block needs. Separators are whitespace and, unless
  ``decimal_comma`` is set, commas.

Only this module builds :class:`~luxkit.errors.ParseError`: it knows the file,
line, column and raw text of every token, so parsers never compute positions.
Tokens are quoted with :func:`luxkit.errors.quote` (short and escaped).
The number stream is fast: a large text is split into lines only as far as the
header goes (:class:`Lines`); the number block is converted in one go, by the
compiled scanner (:mod:`._scan`) in bulk reading, else split once and
converted with numpy; tokens are split out only when something past the
leading numbers needs them, and positions are computed only when a message has
to be reported.
"""

from __future__ import annotations

import bisect
import math
import re
from array import array
from pathlib import Path
from typing import Iterator, Sequence

import numpy as np

from .._input import read_input_bytes
from ..errors import ParseError, ParseWarning, quote
from . import _scan

# unambiguous, so a long token that is not a number fails in linear time; ASCII digits only
# (``\d`` also takes Arabic-Indic and other Unicode digits, which float() would read)
_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")
_TOKEN = re.compile(r"[^\s,]+")
_TOKEN_NO_COMMA = re.compile(r"\S+")
_TRAILER_TOKENS = 4  # non-numbers at the end of a stream left out of its bulk conversion
# separators for str.split() that bytes.split() does not know (the ASCII ones: FS GS RS US)
_STR_ONLY_SPACES = ("\x1c", "\x1d", "\x1e", "\x1f")
# ASCII line ends str.splitlines knows besides CR and LF (data in photometric files)
_SPLITLINES_ONLY = ("\x0b", "\x0c", "\x1c", "\x1d", "\x1e")
_EAGER_LINES_CHARS = 32768  # texts shorter than this are split into lines at once


def decode(data: bytes) -> tuple[str, str]:
    """Decode file bytes to text: UTF-8 (BOM stripped), else Windows-1252/Latin-1.

    Returns
    -------
    text : str
    encoding : str
        ``"utf-8"``, ``"utf-8-sig"``, ``"cp1252"`` or ``"latin-1"``.

    Examples
    --------
    >>> decode(b"\\xef\\xbb\\xbfABC")
    ('ABC', 'utf-8-sig')
    >>> decode("Leuchte \\u00c4".encode("cp1252"))[1]
    'cp1252'
    """
    if data.startswith(b"\xef\xbb\xbf"):
        try:
            return data[3:].decode("utf-8"), "utf-8-sig"
        except UnicodeDecodeError:
            data = data[3:]
    try:
        return data.decode("utf-8"), "utf-8"
    except UnicodeDecodeError:
        pass
    try:
        return data.decode("cp1252"), "cp1252"
    except UnicodeDecodeError:
        return data.decode("latin-1"), "latin-1"


def _lf_line_ends(text: str) -> str:
    """``text`` with every CRLF and CR line end as LF (CRLF first: one line end, not two)."""
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def split_lines(text: str) -> list[str]:
    """The lines of ``text`` split at CR, LF and CRLF (a final line end ends the last line).

    >>> split_lines("a\\r\\nb\\rc\\n\\nd\\n")
    ['a', 'b', 'c', '', 'd']
    """
    if text.isascii() and not any(c in text for c in _SPLITLINES_ONLY):
        return text.splitlines()  # the same lines, in one pass
    # by hand: str.splitlines would also split at form feeds and other separators that
    # are data in photometric files
    lines = _lf_line_ends(text).split("\n")
    if lines[-1] == "":
        lines.pop()
    return lines


class Lines(Sequence[str]):
    """The lines of a text, as :func:`split_lines` gives them, found on demand.

    A reader that takes the header line by line and the rest as one number
    stream (:meth:`text_from`) never splits the data block into lines; a
    message that needs a line, or :attr:`TextReader.lines` indexed anywhere,
    finds it then. Random access past the lines found so far scans forward.

    >>> lines = Lines("a\\r\\nb\\n\\nc")
    >>> len(lines), lines[1], lines[-1], list(lines)
    (4, 'b', 'c', ['a', 'b', '', 'c'])
    >>> lines.text_from(2)
    '\\nc'
    """

    def __init__(self, text: str):
        text = _lf_line_ends(text)
        self._text = text
        self._count = text.count("\n") + (0 if text == "" or text.endswith("\n") else 1)
        self._starts = array("q", [0])  # start offsets of the lines found so far

    def __len__(self) -> int:
        return self._count

    def start(self, index: int) -> int:
        """Offset in the text of line ``index`` (``0 <= index <= len(self)``)."""
        starts, text = self._starts, self._text
        while len(starts) <= index:
            starts.append(text.index("\n", starts[-1]) + 1)
        return starts[index]

    def text_from(self, index: int) -> str:
        """The text from the start of line ``index`` on (line ends as ``\\n``)."""
        return self._text[self.start(index):] if index < self._count else ""

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(self._count))]
        if index < 0:
            index += self._count
        if not 0 <= index < self._count:
            raise IndexError("line index out of range")
        begin = self.start(index)
        end = self._text.find("\n", begin)
        return self._text[begin:] if end < 0 else self._text[begin:end]

    def __iter__(self) -> Iterator[str]:
        for i in range(self._count):
            yield self[i]


def parse_number(token: str) -> float | None:
    """A float from one token (``2228.``, ``.5``, ``1E+03``), or None if it is not one.

    ``nan``, ``inf`` and other words are not numbers in photometric files.

    >>> parse_number("2228."), parse_number(".5"), parse_number("abc")
    (2228.0, 0.5, None)
    """
    if _NUMBER.match(token):
        value = float(token)
        # '1e999' overflows to inf: not a number a photometric file can mean
        return value if math.isfinite(value) else None
    return None


class TextReader:
    """Cursor over the lines of one text, positional and free-format.

    Parameters
    ----------
    text : str
        The decoded text.
    source : str
        Name used in error messages (usually the file name).
    decimal_comma : bool
        If True, a comma inside a number is a decimal point (EULUMDAT);
        otherwise commas separate values (IES).
    strict : bool
        Strict readers raise on anything irregular; lenient ones call
        :meth:`warn` and go on.
    """

    def __init__(self, text: str, source: str = "<string>", *, decimal_comma: bool = False,
                 strict: bool = True):
        # A Ctrl-Z (DOS end-of-file) and anything after it is a trailer, not data.
        cut = text.find("\x1a")
        if cut >= 0:
            text = text[:cut]
        self.source = source
        # a small text is split at once (cheapest); a large one on demand, so that its
        # number block is never split into lines
        self.lines: Sequence[str] = split_lines(text) if len(text) < _EAGER_LINES_CHARS \
            else Lines(text)
        self.pos = 0  # index of the next unread line
        self.decimal_comma = decimal_comma
        self.strict = strict
        self.warnings: list[ParseWarning] = []
        self._stream: _NumberStream | None = None

    # -- errors and warnings ---------------------------------------------
    def error(self, message: str, line_index: "int | StreamMark | None" = None,
              column: int = 1) -> ParseError:
        """A ParseError at 0-based ``line_index`` (default: the last line read) or at a
        :class:`StreamMark`."""
        if isinstance(line_index, StreamMark):
            line_index, column = line_index.resolve()
        elif line_index is None:
            line_index = max(self.pos - 1, 0)
        if line_index >= len(self.lines):
            # end of file: point just past the last character
            line_index = len(self.lines) - 1
            if line_index < 0:
                return ParseError(message, self.source, 1, 1, "")
            column = len(self.lines[line_index]) + 1
        text = self.lines[line_index]
        return ParseError(message, self.source, line_index + 1, column, text)

    def warn(self, message: str, line_index: "int | StreamMark | None" = None,
             column: int = 1) -> None:
        """Record a visible warning (a repair in lenient mode, or a notice)."""
        if isinstance(line_index, StreamMark):
            line_index, column = line_index.resolve()
        if line_index is None:
            self.warnings.append(ParseWarning(message, self.source))
        else:
            self.warnings.append(ParseWarning(message, self.source, line_index + 1, column))

    def problem(self, message: str, line_index: "int | StreamMark | None" = None,
                column: int = 1, repair: str = "") -> None:
        """Raise in strict mode; in lenient mode record ``message; repair`` and go on."""
        if self.strict:
            raise self.error(message, line_index, column)
        self.warn(f"{message}; {repair}" if repair else message, line_index, column)

    # -- positional access -------------------------------------------------
    @property
    def at_end(self) -> bool:
        """Whether every line has been read."""
        return self.pos >= len(self.lines)

    def next_line(self, what: str) -> str:
        """The next whole line (without its line end); error names ``what`` at EOF."""
        if self.pos >= len(self.lines):
            raise self.error(f"expected {what}, found end of file", len(self.lines))
        line = self.lines[self.pos]
        self.pos += 1
        return line

    def line_number(self, what: str, *, integer: bool = False, default: float | None = None) -> float:
        """Read the next line as one number (EULUMDAT positional fields).

        A blank line gives ``default`` if one is given (with a warning in lenient
        mode only), otherwise an error.
        """
        index = self.pos
        line = self.next_line(what)
        token = line.strip()
        if self.decimal_comma:
            token = token.replace(",", ".")
        value = parse_number(token)
        if value is None:
            # a number followed by a unit or comment text: take the leading number
            first = token.split()[0] if token.split() else ""
            lead = parse_number(first)
            col = len(line) - len(line.lstrip()) + 1
            if lead is not None and not self.strict:
                self.warn(f"expected {what} alone on the line, found {quote(token)}; "
                          f"read {quote(first)}", index, col)
                value = lead
            elif token == "" and default is not None and not self.strict:
                self.warn(f"expected {what}, found a blank line; used {default:g}", index, col)
                value = default
            else:
                found = "a blank line" if token == "" else quote(token)
                raise self.error(f"expected {what} (a number), found {found}", index, col)
        if integer:
            if value != round(value):
                col = len(line) - len(line.lstrip()) + 1
                self.problem(f"expected {what} (a whole number), found {quote(token)}", index, col,
                             f"rounded to {round(value)}")
            value = float(round(value))
        return value

    # -- free-format numbers ----------------------------------------------
    def numbers(self, count: int, what: str) -> np.ndarray:
        """The next ``count`` numbers of the free-format stream, as float64.

        The stream starts at the first unread line when first used; after that,
        positional access is no longer possible.
        """
        if self._stream is None:
            self._stream = _NumberStream(self, self.pos)
        return self._stream.take(count, what)

    def text_from(self, index: int) -> str:
        """The text from the start of line ``index`` on (line ends as ``\\n``)."""
        if isinstance(self.lines, Lines):
            return self.lines.text_from(index)
        return "\n".join(self.lines[index:])

    def number(self, what: str) -> float:
        """The next number of the file (``what`` names it in an error)."""
        return float(self.numbers(1, what)[0])

    def trailing_tokens(self) -> list[str]:
        """Tokens left in the stream after the last read number."""
        if self._stream is None:
            self._stream = _NumberStream(self, self.pos)
        return self._stream.rest()

    def stream_position(self, back: int = 0) -> tuple[int, int]:
        """0-based (line index, column) of the next unread stream token, or of the
        token ``back`` places before it (``back=1``: the last number read)."""
        return self.stream_mark(back).resolve()

    def stream_mark(self, back: int = 0, *, column: bool = True) -> "StreamMark":
        """A :class:`StreamMark` for the token :meth:`stream_position` would locate;
        ``column=False`` marks its line only (column 1). Cheap: the position is found
        only if a message uses the mark."""
        if self._stream is None:
            return StreamMark(None, self.pos, False)
        return StreamMark(self._stream, self._stream.index_back(back), column)


class StreamMark:
    """A place in a file for a later message: a token of the number stream, found by
    line and column only when :meth:`resolve` is called (an error or a warning), so
    that reading a good file computes no positions.

    Pass it to :meth:`TextReader.error`, :meth:`~TextReader.warn` or
    :meth:`~TextReader.problem` instead of a line index and column.
    """

    __slots__ = ("_stream", "_index", "_column")

    def __init__(self, stream: "_NumberStream | None", index: int, column: bool):
        self._stream = stream
        self._index = index  # a token index, or a line index without a stream
        self._column = column

    def resolve(self) -> tuple[int, int]:
        """0-based line index and 1-based column (1 for a line-only mark)."""
        if self._stream is None:
            return self._index, 1
        line, col = self._stream.position(self._index)
        return line, col if self._column else 1


class _NumberStream:
    """Tokens of the text from one line on, converted to floats in slices.

    The work is linear in the size of the text: a slice is converted with numpy
    in one go; only a slice that fails is checked block by block and, in a
    failing block, token by token, each token once. A token skipped in lenient
    mode stays in :attr:`tokens` and its index is recorded in :attr:`removed`;
    positions are found by a lazy scan of the lines, at most once per line.
    """

    _BLOCK = 256  # tokens converted together once a slice has failed

    def __init__(self, reader: TextReader, start_line: int):
        self.reader = reader
        self.start_line = start_line
        self._block = reader.text_from(start_line)
        # numpy (like float()) accepts '1_000' and non-ASCII digits ('\u0661\u0662');
        # photometric numbers hold neither
        self._suspicious = "_" in self._block or not self._block.isascii()
        self._tokens: Sequence[str | bytes] | None = None  # split on first use, see tokens
        self.cursor = 0  # index in ``tokens`` of the next unread token
        self._run: np.ndarray | None = None  # floats of the leading all-number tokens
        self._run_tail: int | None = None  # offset in the block of the token after the run
        self.removed: list[int] = []  # indices of the tokens skipped in lenient mode, increasing
        self._removed_less_rank: list[int] = []  # removed[j] - j (non-decreasing), see index_back
        self._line_counts = array("q")  # cumulative token count after each scanned line
        self._scanned = start_line
        self._columns_line = -1  # the line whose token columns are kept in _columns
        self._columns = array("q")
        self._column_matches: Iterator[re.Match] = iter(())

    @property
    def tokens(self) -> Sequence[str | bytes]:
        """Every token of the stream (the block split once, when first needed: a good file
        read by the compiled scanner never needs it)."""
        if self._tokens is None:
            self._tokens = self._split(self._block)
        return self._tokens

    def _split(self, block: str) -> Sequence[str | bytes]:
        block = block.replace(",", "." if self.reader.decimal_comma else " ")
        if block.isascii() and not any(c in block for c in _STR_ONLY_SPACES):
            # bytes tokens split and convert about twice as fast as str ones
            return block.encode("ascii").split()
        return block.split()

    def index_back(self, back: int) -> int:
        """Index in ``tokens`` of the number read ``back`` numbers before the cursor
        (``back=0``: the next token), not counting skipped tokens."""
        # the k-th kept token is at index k + (number of j with removed[j] - j <= k)
        k = max(self.cursor - len(self.removed) - int(back), 0)
        return k + bisect.bisect_right(self._removed_less_rank, k)

    def position(self, k: int) -> tuple[int, int]:
        """0-based line index and 1-based column of ``tokens[k]`` (EOF if past the end).

        Lines are scanned lazily, only as far as token ``k``.
        """
        lines = self.reader.lines
        counts = self._line_counts  # cumulative token count after each scanned line
        while (not counts or counts[-1] <= k) and self._scanned < len(lines):
            line = lines[self._scanned]
            if not self.reader.decimal_comma:
                line = line.replace(",", " ")
            counts.append((counts[-1] if counts else 0) + len(line.split()))
            self._scanned += 1
        if not counts or counts[-1] <= k:
            return len(lines), 1
        i = bisect.bisect_right(counts, k)
        before = counts[i - 1] if i > 0 else 0
        line_index = self.start_line + i
        return line_index, self._column(line_index, k - before)

    def _column(self, line_index: int, n: int) -> int:
        """1-based start column of token ``n`` of a line (1 if there is none).

        The line is scanned only as far as token ``n``; the columns found are kept
        for the line asked last, so positions asked in order cost one scan of it.
        """
        if line_index != self._columns_line:
            pattern = _TOKEN_NO_COMMA if self.reader.decimal_comma else _TOKEN
            self._columns_line = line_index
            self._columns = array("q")
            self._column_matches = pattern.finditer(self.reader.lines[line_index])
        columns = self._columns
        while len(columns) <= n:
            m = next(self._column_matches, None)
            if m is None:
                return 1
            columns.append(m.start() + 1)
        return columns[n]

    def take(self, count: int, what: str) -> np.ndarray:
        count = int(count)
        start, stop = self.cursor, self.cursor + count
        if self._run is None:
            self._run = self._leading_run()
        if stop <= len(self._run):
            self.cursor = stop
            return self._run[start:stop]
        if stop <= len(self.tokens):
            values = self._convert(self.tokens[start:stop])
            if values is not None:
                self.cursor = stop
                return values
        return self._take_checked(count, what)

    def _leading_run(self) -> np.ndarray:
        """The tokens from the first on that are all numbers, converted in one go (a good
        file's whole stream; possibly empty if it holds anything doubtful, which ``take``
        then reads slice by slice).

        When :func:`._scan.kernel_wanted` (numba loaded, or enough read in this process)
        the compiled scanner reads the block itself; otherwise the tokens are split and
        non-numbers at the end (an IES ``END``) are left out first, so that they do not
        cost a second numpy conversion.
        """
        if self._block.isascii() and _scan.kernel_wanted(len(self._block)):
            values, self._run_tail = _scan.leading_numbers(self._block.encode("ascii"),
                                                           self.reader.decimal_comma)
            return values
        tokens = self.tokens
        end = len(tokens)
        while end and len(tokens) - end < _TRAILER_TOKENS and \
                parse_number(self._text(tokens[end - 1])) is None:
            end -= 1
        if not end or self._suspicious:
            return np.empty(0)
        try:
            values = np.array(tokens[:end], dtype=np.float64)
        except ValueError:
            return np.empty(0)
        finite = np.isfinite(values)
        if not finite.all():
            values = values[:int(np.argmin(finite))]  # up to the first non-finite one
        return values

    def _convert(self, chunk: Sequence[str | bytes]) -> np.ndarray | None:
        """``chunk`` as floats if every token is a number, else None."""
        try:
            values = np.array(chunk, dtype=np.float64)
        except ValueError:
            return None
        if not np.isfinite(values).all():
            return None
        if self._suspicious and any("_" in t or not t.isascii()
                                    for t in map(self._text, chunk)):
            return None
        return values

    def _take_checked(self, count: int, what: str) -> np.ndarray:
        """:meth:`take` for a slice with a non-number in it or one that runs past the end:
        raise at the first non-number (strict) or skip each with a warning (lenient)."""
        parts: list[np.ndarray] = []
        have = 0
        i = self.cursor
        while have < count:
            if i >= len(self.tokens):
                # report where the data ran out, and how many were found
                line, _ = self.position(len(self.tokens))
                raise self.reader.error(
                    f"expected {count} {what}, found {have} before the end of file", line)
            block = self.tokens[i:i + min(count - have, self._BLOCK)]
            values = self._convert(block)
            if values is None:
                kept = []
                for j, token in enumerate(block):
                    if parse_number(self._text(token)) is not None:
                        kept.append(token)
                    elif self.reader.strict:
                        raise self._bad_token(i + j, what)
                    else:
                        self._skip(i + j, what)
                values = np.array(kept, dtype=np.float64)
            parts.append(values)
            have += len(values)
            i += len(block)
        self.cursor = i
        return np.concatenate(parts) if len(parts) != 1 else parts[0]

    def _skip(self, k: int, what: str) -> None:
        """Lenient mode: drop the non-numeric token ``k`` with a warning."""
        line, col = self.position(k)
        self.reader.warn(f"expected {what} (numbers), found {quote(self._text(self.tokens[k]))}; "
                         "skipped it", line, col)
        self._removed_less_rank.append(k - len(self.removed))
        self.removed.append(k)

    def _bad_token(self, k: int, what: str) -> ParseError:
        line, col = self.position(k)
        return self.reader.error(f"expected {what} (numbers), found "
                                 f"{quote(self._text(self.tokens[k]))}", line, col)

    def rest(self) -> list[str]:
        """The tokens after the last one read."""
        if self._tokens is None and self._run is not None and self._run_tail is not None \
                and self.cursor == len(self._run):
            # the run ends where the scanner stopped: split only what follows it
            tail = self._block[self._run_tail:]
            return [self._text(t) for t in self._split(tail)] if tail else []
        return [self._text(t) for t in self.tokens[self.cursor:]]

    @staticmethod
    def _text(token: str | bytes) -> str:
        """A token as text (bytes tokens are ASCII)."""
        return token.decode("ascii") if isinstance(token, bytes) else token


def read_bytes(path: str | Path, *, what: str = "a photometric file") -> bytes:
    """The bytes of the regular file ``path``, size-capped (:func:`luxkit._input.read_input_bytes`);
    a missing, irregular or too large file is an InputError, not an OSError."""
    return read_input_bytes(path, what=what)

"""PDF backend of :mod:`luxkit.report`: a :class:`~luxkit.report.Sheet` flowed onto pages.

Every page is one matplotlib figure of the paper's size, written with
``PdfPages`` (vector; DejaVu Sans embedded as TrueType subsets). Text is placed
in points from the page's top-left corner and measured with matplotlib's own
text-to-path metrics before it is placed, so nothing is drawn past the margins:
long values wrap, wide tables shrink (to 6 pt) and then split into column
groups, long tables and notes continue on the next page with their header.
Pictures are drawn by their own functions into subfigures at the places the
flow gives them (a picture's note under it), laid out until constrained layout
settles and pulled inside their box (:func:`settle_layout`). Each page ends with the footer (file name,
sha256, luxkit version, page number).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from .._io import atomic_output
from .layout import PAPER_SIZES, Facts, Notes, Picture, Sheet, Table

MARGIN_X_PT = 42.0
MARGIN_TOP_PT = 40.0
MARGIN_BOTTOM_PT = 46.0
FOOTER_BASELINE_PT = 24.0  # from the bottom edge
GAP_PT = 14.0  # between blocks side by side
BLOCK_GAP_PT = 12.0  # between rows of blocks
TITLE_PT, SUBTITLE_PT, SECTION_PT, BLOCK_TITLE_PT = 16.0, 9.0, 12.0, 8.5
BODY_PT, TABLE_PT, MIN_TABLE_PT, NOTE_PT, FOOTER_PT = 7.5, 7.0, 6.0, 6.5, 6.0
LINE = 1.45  # line pitch / font size
CELL_PAD_PT = 3.0

_INK, _GREY, _RULE, _SHADE, _HEAD = "#1a1a1a", "#555555", "#9a9a9a", "#f1f3f6", "#dde3ec"


@lru_cache(maxsize=1 << 16)
def text_width_pt(text: str, size: float, bold: bool = False) -> float:
    """Width of ``text`` in points at ``size`` (DejaVu Sans, as drawn)."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import text_to_path

    if not text:
        return 0.0
    prop = FontProperties(size=size, weight="bold" if bold else "normal")
    return float(text_to_path.get_text_width_height_descent(text, prop, ismath=False)[0])


def wrap(text: str, width_pt: float, size: float, bold: bool = False) -> list[str]:
    """``text`` broken into lines no wider than ``width_pt`` (words, then characters).

    A word too long for a line is cut where :func:`fitting_prefix` says, so a
    word of n characters costs O(n log n) measured characters, not O(n^2). A line
    whose summed character advances stay :data:`SURE_FIT` inside the width is taken
    without measuring it (kerning moves a line by far less); only the last words
    before a break are measured.
    """
    lines: list[str] = []
    sure = SURE_FIT * width_pt
    for para in text.split("\n"):
        line, estimate = "", 0.0
        for word in para.split(" "):
            trial = f"{line} {word}" if line else word
            grown = estimate + _estimate_pt(trial[len(line):], size, bold)
            if grown <= sure or fitting_prefix(trial, width_pt, size, bold) == len(trial):
                line, estimate = trial, grown
                continue
            if line:
                lines.append(line)
            k = fitting_prefix(word, width_pt, size, bold)
            while k < len(word):
                lines.append(word[:k])
                word = word[k:]
                k = fitting_prefix(word, width_pt, size, bold)
            line, estimate = word, _estimate_pt(word, size, bold)
        lines.append(line)
    return lines


#: :func:`wrap` takes a line without measuring it when its estimated width is below
#: this fraction of the width.
SURE_FIT = 0.96


def _estimate_pt(text: str, size: float, bold: bool) -> float:
    """Width of ``text`` from its characters' advances (points; kerning left out)."""
    return sum(_advance_pt(c, size, bold) for c in text)


@lru_cache(maxsize=4096)
def _advance_pt(char: str, size: float, bold: bool) -> float:
    """How far one more ``char`` moves the end of a text, points (an estimate)."""
    return text_width_pt(char * 2, size, bold) - text_width_pt(char, size, bold)


def fitting_prefix(text: str, width_pt: float, size: float, bold: bool = False) -> int:
    """The most leading characters of ``text`` (at least one) no wider than ``width_pt``.

    The break is estimated from the characters' advances summed, then found with
    the measured width (:func:`text_width_pt`) by galloping from the estimate and
    bisecting, so only texts about a line long are measured: O(k log k)
    characters for a line of k, however long ``text`` is.
    """
    n = len(text)
    if n <= 1:
        return n
    guess, used = 0, 0.0
    while guess < n:
        used += _advance_pt(text[guess], size, bold)
        if used > width_pt:
            break
        guess += 1

    def fits(k: int) -> bool:
        return text_width_pt(text[:k], size, bold) <= width_pt

    guess = min(max(guess, 1), n)
    good, bad, step = 0, n + 1, 1  # text[:good] fits, text[:bad] does not
    if fits(guess):  # gallop up to a prefix that does not fit
        good = guess
        while good < n and bad > n:
            k = min(good + step, n)
            good, bad = (k, bad) if fits(k) else (good, k)
            step *= 2
        if good == n:
            return n
    else:  # gallop down to one that fits (or to one character)
        bad = guess
        while not good:
            k = max(bad - step, 1)
            good, bad = (k, bad) if k == 1 or fits(k) else (good, k)
            step *= 2
    while bad - good > 1:  # bisect: text[:good] fits, text[:bad] does not
        mid = (good + bad) // 2
        if fits(mid):
            good = mid
        else:
            bad = mid
    return good


# ---------------------------------------------------------------------------
# pages
# ---------------------------------------------------------------------------

class _Page:
    """One page: a figure, and text placed in points from the top-left corner."""

    def __init__(self, size_pt):
        from matplotlib.figure import Figure
        from matplotlib.transforms import Affine2D

        self.w, self.h = size_pt
        self.fig = Figure(figsize=(self.w / 72.0, self.h / 72.0))
        self.pt = Affine2D().scale(1.0 / 72.0) + self.fig.dpi_scale_trans
        self.top = MARGIN_TOP_PT
        self.pictures: list[tuple[Picture, tuple[float, float, float, float]]] = []

    @property
    def left(self) -> float:
        return MARGIN_X_PT

    @property
    def width(self) -> float:
        return self.w - 2 * MARGIN_X_PT

    @property
    def room(self) -> float:
        return self.h - MARGIN_BOTTOM_PT - self.top

    @property
    def empty(self) -> bool:
        return self.top <= MARGIN_TOP_PT + 1e-6

    def text(self, x, baseline, s, size, *, bold=False, ha="left", color=_INK, italic=False):
        """``s`` drawn as it is (no mathtext: "$5 and $10" stays so), as measured."""
        self.fig.text(x, self.h - baseline, s, fontsize=size, ha=ha, va="baseline",
                      fontweight="bold" if bold else "normal", color=color,
                      fontstyle="italic" if italic else "normal", transform=self.pt,
                      parse_math=False, usetex=False)

    def rect(self, x, top, w, h, colour):
        from matplotlib.patches import Rectangle

        self.fig.add_artist(Rectangle((x, self.h - top - h), w, h, transform=self.pt,
                                      facecolor=colour, edgecolor="none", zorder=0))

    def rule(self, x0, x1, y, colour=_RULE, lw=0.6):
        from matplotlib.lines import Line2D

        self.fig.add_artist(Line2D([x0, x1], [self.h - y, self.h - y], transform=self.pt,
                                   color=colour, linewidth=lw))

    def draw_pictures(self) -> None:
        """Each picture into a subfigure at its place (one grid over the whole page)."""
        import numpy as np

        if not self.pictures:
            return
        self.fig.set_layout_engine("constrained", w_pad=1 / 72, h_pad=1 / 72, wspace=0.0,
                                   hspace=0.0)
        xs = sorted({0.0, self.w} | {v for _, (x, _t, w, _h) in self.pictures
                                     for v in (x, x + w)})
        ys = sorted({0.0, self.h} | {v for _, (_x, t, _w, h) in self.pictures
                                     for v in (t, t + h)})
        gs = self.fig.add_gridspec(len(ys) - 1, len(xs) - 1, width_ratios=np.diff(xs),
                                   height_ratios=np.diff(ys), wspace=0, hspace=0,
                                   left=0, right=1, top=1, bottom=0)
        # the page's own text and rules do not move the pictures: hidden while the
        # layout settles, the passes draw only the pictures
        page = [a for a in (*self.fig.texts, *self.fig.artists, *self.fig.lines,
                            *self.fig.patches) if a.get_visible()]
        for a in page:
            a.set_visible(False)
        for pic, (x, t, w, h) in self.pictures:
            sub = self.fig.add_subfigure(gs[ys.index(t):ys.index(t + h),
                                            xs.index(x):xs.index(x + w)])
            pic.draw(sub)
        settle_layout(self.fig)
        for a in page:
            a.set_visible(True)


def settle_layout(fig, passes: int = 6) -> None:
    """Lay out ``fig``'s panels for good: constrained layout until the axes stop moving,
    then frozen, and each panel's axes pulled in where its drawing still overflows.

    Constrained layout needs a few passes when tick labels, colour bars and fixed
    aspects depend on each other, and even then an axis label of an equal-aspect
    axes can stick out of its panel by a few points; :func:`_pull_in` fixes that.
    A panel whose axes were all placed by hand (``add_axes``: a project report's
    plans) is left as its drawing function placed it.
    """
    import matplotlib
    import numpy as np

    if not any(_managed(ax) for ax in fig.get_axes()):
        passes = 0  # every axes placed by hand (add_axes): nothing for the engine to do
    before = None
    renderer = _measuring_renderer(fig, hinting=matplotlib.rcParams["text.hinting"])
    for _ in range(passes):
        _draw_without_rendering(fig, renderer)
        now = np.array([ax.get_position().bounds for ax in fig.get_axes()])
        if before is not None and now.shape == before.shape and \
                np.abs(now - before).max() < 1e-4:
            break
        before = now
    # no engine at all (not the "none" placeholder): savefig then draws the page once,
    # not a second time to lay out what is already laid out
    with matplotlib.rc_context({"figure.autolayout": False,
                                "figure.constrained_layout.use": False}):
        fig.set_layout_engine(None)
    with matplotlib.rc_context({"text.hinting": "none"}):  # measure text as the PDF has it
        for panel in fig.subfigs or [fig]:
            if any(_managed(ax) for ax in panel.axes):  # hand-placed panels keep their
                _pull_in(fig, panel)                      # own margins


@lru_cache(maxsize=8)
def _renderer(width_px: float, height_px: float, dpi: float, hinting: str):
    from matplotlib.backends.backend_agg import RendererAgg

    return RendererAgg(width_px, height_px, dpi)


def _measuring_renderer(fig, *, hinting: str):
    """An Agg renderer of ``fig``'s size, shared by every page of that size and text hinting.

    matplotlib caches text metrics per renderer, so the layout passes of all the pages
    (and of every sheet of a batch) measure each label once instead of once per pass;
    the hinting is part of the key because it changes what a text measures.
    """
    return _renderer(float(fig.bbox.width), float(fig.bbox.height), float(fig.dpi), hinting)


def _draw_without_rendering(fig, renderer) -> None:
    """``fig.draw_without_rendering()`` with ``renderer`` (the artists' state updated,
    nothing painted); matplotlib's own method when the renderer cannot switch drawing off."""
    disabled = getattr(renderer, "_draw_disabled", None)
    if disabled is None:  # pragma: no cover - matplotlib < 3.4
        fig.draw_without_rendering()
        return
    with disabled():
        fig.draw(renderer)


def _managed(ax) -> bool:
    """True for axes that constrained layout places (those of a grid spec)."""
    return ax.get_subplotspec() is not None


def _drawn_extent(panel, renderer):
    """Display-space box around the axes (with their labels), legends and texts of a panel."""
    from matplotlib.text import Text
    from matplotlib.transforms import Bbox

    boxes = []
    for ax in panel.axes:
        try:
            boxes.append(ax.get_tightbbox(renderer))
        except ValueError:  # an empty spine path (polar axes): the frame and the texts
            boxes.append(ax.get_window_extent(renderer))
            boxes += [t.get_window_extent(renderer) for t in ax.findobj(Text)
                      if t.get_visible() and t.get_text().strip()]
    boxes += [a.get_window_extent(renderer) for a in panel.legends]
    boxes += [t.get_window_extent(renderer) for t in panel.texts if t.get_text().strip()]
    boxes = [b for b in boxes if b is not None and b.width > 0 and b.height > 0]
    return Bbox.union(boxes) if boxes else None


def _pull_in(fig, panel, rounds: int = 8) -> None:
    """Shrink the axes of ``panel`` towards its inside until all it draws lies within it.

    Scaled alike in x and y (an equal-aspect axes anchored to one side only moves
    its far side when both change), a little more each round than the overflow.
    """
    import matplotlib

    renderer = _measuring_renderer(fig, hinting=matplotlib.rcParams["text.hinting"])
    box = panel.bbox
    pad = 1.0 * fig.dpi / 72.0
    for _ in range(rounds):
        got = _drawn_extent(panel, renderer)
        if got is None:
            return
        left = max(0.0, box.x0 + pad - got.x0)
        right = max(0.0, got.x1 - (box.x1 - pad))
        bottom = max(0.0, box.y0 + pad - got.y0)
        top = max(0.0, got.y1 - (box.y1 - pad))
        if not (left or right or bottom or top):
            return
        k = min(1.0 - 1.5 * (left + right) / box.width, 1.0 - 1.5 * (bottom + top) / box.height)
        cx = box.x0 + (box.width + left - right) / 2
        cy = box.y0 + (box.height + bottom - top) / 2
        to_fig = fig.transFigure.inverted()
        for ax in panel.axes:
            p = ax.get_position(original=True).transformed(fig.transFigure)
            corners = [(cx + (x - cx) * k, cy + (y - cy) * k) for x, y in ((p.x0, p.y0),
                                                                          (p.x1, p.y1))]
            (fx0, fy0), (fx1, fy1) = to_fig.transform(corners)
            ax.set_position([fx0, fy0, fx1 - fx0, fy1 - fy0])


# ---------------------------------------------------------------------------
# blocks: measure and draw
# ---------------------------------------------------------------------------

def _title_height(title: str) -> float:
    return BLOCK_TITLE_PT * LINE + 2.0 if title else 0.0


def _draw_title(page: _Page, x: float, title: str) -> None:
    if title:
        page.text(x, page.top + BLOCK_TITLE_PT, title, BLOCK_TITLE_PT, bold=True)


@dataclass
class _FactsLayout:
    label_w: float
    lines: list[tuple[list[str], list[str]]]

    @property
    def height(self) -> float:
        return sum(max(len(a), len(b)) for a, b in self.lines) * BODY_PT * LINE


def _facts_layout(block: Facts, width: float) -> _FactsLayout:
    label_w = min(max(text_width_pt(k, BODY_PT, True) for k, _ in block.rows) + 8.0,
                  0.45 * width)
    lines = [(wrap(k, label_w - 8.0, BODY_PT, True), wrap(v, width - label_w, BODY_PT))
             for k, v in block.rows]
    return _FactsLayout(label_w, lines)


def _facts_height(block: Facts, width: float) -> float:
    return _title_height(block.title) + _facts_layout(block, width).height


def _draw_facts(page: _Page, block: Facts, x: float, width: float) -> None:
    lay = _facts_layout(block, width)
    _draw_title(page, x, block.title)
    y = page.top + _title_height(block.title)
    pitch = BODY_PT * LINE
    for k, (label, value) in enumerate(lay.lines):
        n = max(len(label), len(value))
        if k % 2 == 0:
            page.rect(x, y, width, n * pitch, _SHADE)
        for i, s in enumerate(label):
            page.text(x + 2.0, y + (i + 0.75) * pitch, s, BODY_PT, bold=True)
        for i, s in enumerate(value):
            page.text(x + lay.label_w, y + (i + 0.75) * pitch, s, BODY_PT)
        y += n * pitch


def _picture_note(block: Picture, width: float) -> list[str]:
    return wrap(block.note, width, NOTE_PT) if block.note else []


def _picture_note_height(block: Picture, width: float) -> float:
    lines = _picture_note(block, width)
    return len(lines) * NOTE_PT * LINE + 2.0 if lines else 0.0


def _header_cells(row) -> list[tuple[str, int]]:
    return [(c, 1) if isinstance(c, str) else (str(c[0]), int(c[1])) for c in row]


@dataclass
class _TableLayout:
    """A table (or one column group of it) at a font size with its column widths."""

    table: Table
    size: float
    col_w: list[float]
    note: list[str]
    #: numeric tables: (digits, points, figure-space gap) per column after the first
    figures: list[tuple[int, int, int]] | None = None

    @property
    def pitch(self) -> float:
        return self.size * LINE

    def height(self, n_rows: int, *, note: bool = True) -> float:
        """Height in points with ``n_rows`` body rows (and the note)."""
        below = len(self.note) * NOTE_PT * LINE + 2.0 if note and self.note else 0.0
        return _title_height(self.table.title) + (len(self.table.header) + n_rows) * \
            self.pitch + below


_NUMERIC = re.compile(r"[0-9.]*")
FIGURE_SPACE, PUNCTUATION_SPACE = "\u2007", "\u2008"


def _is_numeric(t: Table) -> bool:
    """True when every body cell but the first of each row is digits and points only."""
    return all(_NUMERIC.fullmatch(c) for r in t.rows for c in r[1:])


def _figure_widths(size: float) -> tuple[float, float]:
    """Widths of a digit (= figure space) and of a point (= punctuation space), points.

    DejaVu Sans has tabular figures and no kerning between digits, points and these
    spaces, so a string of them is exactly as wide as the sum of its characters.
    """
    return text_width_pt("0", size), text_width_pt(".", size)


def _column_figures(t: Table) -> list[tuple[int, int]]:
    """(most digits, most points) of each column after the first."""
    n = len(t.rows[0]) if t.rows else 1
    out = []
    for j in range(1, n):
        cells = [r[j] for r in t.rows]
        out.append((max(len(c) - c.count(".") for c in cells), max(c.count(".") for c in cells)))
    return out


def _natural_widths(t: Table, size: float) -> list[float]:
    """Column widths in points; numeric columns are whole figure spaces wide past their
    widest number (see :func:`_figure_row`)."""
    w = _text_widths(t, size)
    if _is_numeric(t) and t.rows:
        digit, point = _figure_widths(size)
        for j, (d, p) in enumerate(_column_figures(t), 1):
            base = d * digit + p * point
            w[j] = base + math.ceil((w[j] - base) / digit - 1e-9) * digit
    return w


def _text_widths(t: Table, size: float) -> list[float]:
    n = len(t.header[0]) if t.header else len(t.rows[0])
    n = max([n] + [len(r) for r in t.rows])
    w = [0.0] * n
    numeric = _is_numeric(t)
    digit, point = _figure_widths(size)
    for r in t.rows:
        w[0] = max(w[0], text_width_pt(r[0], size))
        for i, c in enumerate(r[1:], 1):  # numbers: exact sums of figure widths
            cw = (len(c) - c.count(".")) * digit + c.count(".") * point if numeric \
                else text_width_pt(c, size)
            w[i] = max(w[i], cw)
    spans = []
    for row in t.header:
        i = 0
        for text, span in _header_cells(row):
            tw = text_width_pt(text, size, True)
            if span == 1:
                w[i] = max(w[i], tw)
            else:
                spans.append((i, span, tw))
            i += span
    w = [x + 2 * CELL_PAD_PT for x in w]
    for i, span, tw in spans:  # widen the columns under a wide spanning cell
        short = tw + 2 * CELL_PAD_PT - sum(w[i:i + span])
        if short > 0:
            for j in range(i, i + span):
                w[j] += short / span
    return w


def _column_groups(t: Table, size: float, width: float) -> list[Table]:
    """``t`` split into tables of whole columns that fit ``width``, the first repeated."""
    w = _natural_widths(t, size)
    groups: list[list[int]] = []
    current: list[int] = []
    used = w[0]
    for j in range(1, len(w)):
        if current and used + w[j] > width:
            groups.append(current)
            current, used = [], w[0]
        current.append(j)
        used += w[j]
    groups.append(current)
    out = []
    for cols in groups:
        keep = [0] + cols
        header = tuple(tuple(row[k] for k in keep) for row in t.header)
        first, last = _header_cells(t.header[0])[cols[0]][0], \
            _header_cells(t.header[0])[cols[-1]][0]
        out.append(Table(f"{t.title}, {first} to {last}", header,
                         tuple(tuple(r[k] for k in keep) for r in t.rows), t.note, t.width))
    return out


def _has_spans(t: Table) -> bool:
    return any(span > 1 for row in t.header for _, span in _header_cells(row))


@lru_cache(maxsize=64)
def table_layouts(t: Table, width: float) -> list[_TableLayout]:
    """The layouts of a table at ``width``: one, or one per column group."""
    size = TABLE_PT
    while size > MIN_TABLE_PT and sum(_natural_widths(t, size)) > width:
        size = round(size - 0.5, 2)
    parts = [t]
    if sum(_natural_widths(t, size)) > width and not _has_spans(t):
        parts = _column_groups(t, size, width)
    out = []
    for part in parts:
        w = _natural_widths(part, size)
        extra = max(0.0, width - sum(w)) / len(w)
        note = wrap(part.note, width, NOTE_PT) if part.note else []
        if not (_is_numeric(part) and part.rows):
            out.append(_TableLayout(part, size, [x + extra for x in w], note))
            continue
        digit, point = _figure_widths(size)
        more = math.floor(extra / digit)  # stretch by whole figure spaces
        figures = [(d, p, round((w[j] - d * digit - p * point) / digit) + more)
                   for j, (d, p) in enumerate(_column_figures(part), 1)]
        col_w = [w[0] + extra] + [(d + g) * digit + p * point for d, p, g in figures]
        out.append(_TableLayout(part, size, col_w, note, figures))
    return out


def _figure_row(cells, figures) -> str:
    """Numeric cells as one string, each right-aligned in its column by figure and
    punctuation spaces (one text per row instead of one per cell: a 1-degree table
    has 65 000 cells)."""
    parts = []
    for cell, (d, p, g) in zip(cells, figures):
        digits, points = len(cell) - cell.count("."), cell.count(".")
        parts.append(FIGURE_SPACE * (d - digits + g) + PUNCTUATION_SPACE * (p - points) + cell)
    return "".join(parts)


def _draw_table(page: _Page, lay: _TableLayout, rows: range, x: float, *,
                continued: bool, last: bool) -> None:
    t = lay.table
    title = t.title + (" (continued)" if continued else "")
    _draw_title(page, x, title)
    y = page.top + _title_height(title)
    pitch, size = lay.pitch, lay.size
    edges = [x]
    for w in lay.col_w:
        edges.append(edges[-1] + w)
    page.rect(x, y, edges[-1] - x, len(t.header) * pitch, _HEAD)
    for row in t.header:
        i = 0
        for text, span in _header_cells(row):
            lo, hi = edges[i], edges[i + span]
            if i == 0:
                page.text(lo + CELL_PAD_PT, y + 0.72 * pitch, text, size, bold=True)
            else:
                page.text((lo + hi) / 2, y + 0.72 * pitch, text, size, bold=True, ha="center")
                if span > 1:
                    page.rule(lo + 2, hi - 2, y + pitch - 0.5, lw=0.4)
            i += span
        y += pitch
    for k in rows:
        if k % 2 == 1:
            page.rect(x, y, edges[-1] - x, pitch, _SHADE)
        row = t.rows[k]
        page.text(edges[0] + CELL_PAD_PT, y + 0.72 * pitch, row[0], size, bold=True)
        if lay.figures is not None:
            page.text(edges[1] - CELL_PAD_PT, y + 0.72 * pitch, _figure_row(row[1:], lay.figures),
                      size)
        else:
            for i, cell in enumerate(row[1:], 1):
                page.text(edges[i + 1] - CELL_PAD_PT, y + 0.72 * pitch, cell, size, ha="right")
        y += pitch
    page.rule(x, edges[-1], y)
    if last and lay.note:
        y += 2.0
        for line in lay.note:
            page.text(x, y + NOTE_PT * 1.1, line, NOTE_PT, color=_GREY, italic=True)
            y += NOTE_PT * LINE


def _notes_lines(block: Notes, width: float) -> list[str]:
    out = []
    for line in block.lines:
        parts = wrap(line, width - 10.0, BODY_PT)
        out += ["\u2022 " + parts[0]] + ["  " + p for p in parts[1:]]
    return out


def _draw_notes(page: _Page, title: str, lines: list[str], x: float) -> None:
    _draw_title(page, x, title)
    y = page.top + _title_height(title)
    for line in lines:
        page.text(x, y + BODY_PT * 1.1, line, BODY_PT)
        y += BODY_PT * LINE


# ---------------------------------------------------------------------------
# the flow
# ---------------------------------------------------------------------------

def _rows_of(blocks) -> list[list]:
    """Consecutive blocks packed side by side while their widths add up to at most 1."""
    rows: list[list] = []
    current: list = []
    used = 0.0
    for b in blocks:
        if current and used + b.width > 1.0 + 1e-9:
            rows.append(current)
            current, used = [], 0.0
        current.append(b)
        used += b.width
    if current:
        rows.append(current)
    return rows


class _Flow:
    def __init__(self, doc: Sheet, size_pt):
        self.doc = doc
        self.size = size_pt
        self.pages = [_Page(size_pt)]

    @property
    def page(self) -> _Page:
        return self.pages[-1]

    def new_page(self) -> None:
        self.pages.append(_Page(self.size))

    def ensure(self, need: float) -> None:
        if need > self.page.room and not self.page.empty:
            self.new_page()

    def title_block(self) -> None:
        p = self.page
        x, width = p.left, p.width
        lines = wrap(self.doc.title, width, TITLE_PT, True)
        for line in lines:
            p.text(x, p.top + TITLE_PT, line, TITLE_PT, bold=True)
            p.top += TITLE_PT * 1.25
        for line in wrap(self.doc.subtitle, width, SUBTITLE_PT):
            p.text(x, p.top + SUBTITLE_PT, line, SUBTITLE_PT, color=_GREY)
            p.top += SUBTITLE_PT * LINE
        p.top += 4.0
        p.rule(x, x + width, p.top, colour="#1f4e9c", lw=1.2)
        p.top += 8.0

    def section(self, sec) -> None:
        if sec.new_page and not self.page.empty:
            self.new_page()
        heading = SECTION_PT * LINE + 2.0
        rows = _rows_of(sec.blocks)
        first = True
        for row in rows:
            if len(row) > 1 and self._row_height(row) > self._full_room():
                rows_one = [[b] for b in row]
            else:
                rows_one = [row]
            for r in rows_one:
                self.ensure((heading if first else 0.0) + self._min_height(r))
                if first:
                    self.page.text(self.page.left, self.page.top + SECTION_PT, sec.title,
                                   SECTION_PT, bold=True, color="#1f4e9c")
                    self.page.top += heading
                    first = False
                self._place(r)

    def _full_room(self) -> float:
        return self.size[1] - MARGIN_BOTTOM_PT - MARGIN_TOP_PT

    def _widths(self, row) -> list[float]:
        n = len(row)
        width = self.page.width
        return [b.width * width - GAP_PT * (n - 1) / n if n > 1 else b.width * width
                for b in row]

    def _block_height(self, b, w: float) -> float:
        if isinstance(b, Facts):
            return _facts_height(b, w)
        if isinstance(b, Picture):
            return _title_height(b.title) + w * b.aspect + _picture_note_height(b, w)
        if isinstance(b, Notes):
            return _title_height(b.title) + len(_notes_lines(b, w)) * BODY_PT * LINE
        return sum(lay.height(len(lay.table.rows)) for lay in table_layouts(b, w)) + \
            BLOCK_GAP_PT * (len(table_layouts(b, w)) - 1)

    def _row_height(self, row) -> float:
        return max(self._block_height(b, w) for b, w in zip(row, self._widths(row)))

    def _splittable(self, row) -> bool:
        return len(row) == 1 and isinstance(row[0], (Table, Notes))

    def _min_height(self, row) -> float:
        if not self._splittable(row):
            return min(self._row_height(row), self._full_room())
        b, w = row[0], self._widths(row)[0]
        if isinstance(b, Notes):
            return _title_height(b.title) + min(3, len(b.lines)) * BODY_PT * LINE
        lay = table_layouts(b, w)[0]
        return lay.height(min(len(b.rows), 4))

    def _place(self, row) -> None:
        if self._splittable(row):
            b, w = row[0], self._widths(row)[0]
            if isinstance(b, Notes):
                self._place_notes(b, w)
            else:
                for k, lay in enumerate(table_layouts(b, w)):
                    if k:
                        self.ensure(lay.height(min(len(b.rows), 4)))
                    self._place_table(lay)
            return
        widths = self._widths(row)
        height = self._row_height(row)
        if height > self.page.room:  # a single picture taller than a page: shrink it
            scale = self.page.room / height
            widths = [w * scale for w in widths]
            height = self.page.room
        x = self.page.left
        for b, w in zip(row, widths):
            self._place_block(b, x, w)
            x += w + GAP_PT
        self.page.top += height + BLOCK_GAP_PT

    def _place_block(self, b, x: float, w: float) -> None:
        p = self.page
        if isinstance(b, Facts):
            _draw_facts(p, b, x, w)
        elif isinstance(b, Picture):
            _draw_title(p, x, b.title)
            top = p.top + _title_height(b.title)
            p.pictures.append((b, (x, top, w, w * b.aspect)))
            y = top + w * b.aspect + 2.0
            for line in _picture_note(b, w):
                p.text(x, y + NOTE_PT * 1.1, line, NOTE_PT, color=_GREY, italic=True)
                y += NOTE_PT * LINE
        elif isinstance(b, Notes):
            _draw_notes(p, b.title, _notes_lines(b, w), x)
        else:
            lay = table_layouts(b, w)[0]
            _draw_table(p, lay, range(len(b.rows)), x, continued=False, last=True)

    def _place_table(self, lay: _TableLayout) -> None:
        """Rows page by page, the header repeated; the note under the last part."""
        n = len(lay.table.rows)
        start = 0
        while start < n:
            last = lay.height(n - start) <= self.page.room
            if last:
                end = n
            else:
                fit = int((self.page.room - lay.height(0, note=False)) // lay.pitch)
                end = min(start + fit, n - 1)
                if end - start < min(4, n - start) and not self.page.empty:
                    self.new_page()
                    continue
                end = max(end, start + 1)
            _draw_table(self.page, lay, range(start, end), self.page.left,
                        continued=start > 0, last=last)
            self.page.top += lay.height(end - start, note=last) + BLOCK_GAP_PT
            start = end
            if start < n:
                self.new_page()

    def _place_notes(self, b: Notes, w: float) -> None:
        lines = _notes_lines(b, w)
        title, pitch = b.title, BODY_PT * LINE
        while lines:
            fit = int((self.page.room - _title_height(title)) // pitch)
            if fit < 1:
                self.new_page()
                continue
            _draw_notes(self.page, title, lines[:fit], self.page.left)
            self.page.top += _title_height(title) + min(fit, len(lines)) * pitch + BLOCK_GAP_PT
            lines = lines[fit:]
            title = f"{b.title} (continued)"
            if lines:
                self.new_page()

    def footers(self) -> None:
        n = len(self.pages)
        for k, p in enumerate(self.pages, 1):
            number = f"page {k} / {n}"
            room = p.width - text_width_pt(number, FOOTER_PT) - 12.0
            text = self.doc.footer
            lines = [text] if text_width_pt(text, FOOTER_PT) <= room else \
                wrap(text.replace("  \u00b7  ", "\n", 1), room, FOOTER_PT)
            y = p.h - FOOTER_BASELINE_PT - (len(lines) - 1) * FOOTER_PT * 1.3
            p.rule(p.left, p.left + p.width, y - FOOTER_PT * 1.6, colour="#c8c8c8", lw=0.5)
            for i, line in enumerate(lines):
                p.text(p.left, y + i * FOOTER_PT * 1.3, line, FOOTER_PT, color=_GREY)
            p.text(p.left + p.width, y, number, FOOTER_PT, color=_GREY, ha="right")


def pages(doc: Sheet, paper: str = "a4") -> list:
    """The pages of ``doc`` as matplotlib figures (pictures drawn, footers on)."""
    flow = _Flow(doc, PAPER_SIZES[paper])
    flow.title_block()
    for sec in doc.sections:
        flow.section(sec)
    flow.footers()
    for p in flow.pages:
        p.draw_pictures()
    return [p.fig for p in flow.pages]


def write_pdf(doc: Sheet, path: Path, *, paper: str = "a4", force: bool = False) -> Path:
    """Write ``doc`` as a PDF (atomically)."""
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages

    meta = {"Title": doc.title, "Subject": doc.kind[:1].upper() + doc.kind[1:],
            "Creator": f"luxkit {doc.version}", "CreationDate": None}
    with matplotlib.rc_context({"pdf.fonttype": 42, "font.family": "DejaVu Sans"}):
        figures = pages(doc, paper)
        with atomic_output(path, force=force) as tmp:
            with PdfPages(tmp, metadata=meta) as pdf:
                for fig in figures:
                    pdf.savefig(fig)
    return path

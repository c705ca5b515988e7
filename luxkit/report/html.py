"""HTML backend of :mod:`luxkit.report`: a :class:`~luxkit.report.Sheet` as one HTML file.

The page needs nothing else: the pictures are inline SVG (text drawn as paths,
so no font is fetched), the style sheet is inline, there is no script and no
external reference of any kind (no ``src``, ``href`` to another file, ``url()``
or ``@import``). The layout is responsive: blocks side by side on a wide
screen wrap below each other on a phone, wide tables scroll inside their box,
pictures scale to the width.
"""

from __future__ import annotations

import html
import io
import re

from .layout import Facts, Notes, Picture, Sheet, Table
from .pdf import settle_layout

#: Width of the text block the pictures are drawn for, inches (A4 less margins).
PICTURE_WIDTH_IN = 7.1

_CSS = """
:root { --ink: #1a1a1a; --grey: #555; --accent: #1f4e9c; --shade: #f1f3f6; --head: #dde3ec; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--ink); background: #fff; overflow-wrap: anywhere;
       font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; }
main, header, footer { max-width: 62rem; margin: 0 auto; padding: 0 1rem; }
header { padding-top: 1.2rem; border-bottom: 3px solid var(--accent); }
h1 { font-size: 1.6rem; margin: 0 0 .2rem; }
header p { margin: 0 0 .6rem; color: var(--grey); }
h2 { color: var(--accent); font-size: 1.2rem; margin: 1.6rem 0 .6rem; }
h3 { font-size: .95rem; margin: 0 0 .35rem; }
.row { display: flex; flex-wrap: wrap; gap: 1rem 1.4rem; align-items: flex-start; }
.block { flex: 1 1 var(--w, 100%); min-width: min(100%, 19rem); }
figure { margin: 0; }
figure svg { display: block; width: 100%; height: auto; }
.scroll { overflow-x: auto; -webkit-overflow-scrolling: touch; }
table { border-collapse: collapse; font-size: .8rem; font-variant-numeric: tabular-nums; }
table.facts { width: 100%; }
table.facts th { text-align: left; padding: .15rem .8rem .15rem .3rem; white-space: nowrap;
                 vertical-align: top; }
table.facts td { padding: .15rem .3rem; }
table.facts tr:nth-child(odd) { background: var(--shade); }
table.data thead th { background: var(--head); padding: .15rem .45rem; white-space: nowrap; }
table.data td { padding: .1rem .45rem; text-align: right; white-space: nowrap; }
table.data tbody th { text-align: left; padding: .1rem .45rem; white-space: nowrap; }
table.data tbody tr:nth-child(even) { background: var(--shade); }
table.data { border-bottom: 1px solid #9a9a9a; }
.note { color: var(--grey); font-style: italic; font-size: .78rem; margin: .3rem 0 0; }
ul { margin: 0; padding-left: 1.2rem; font-size: .85rem; }
footer { margin-top: 2rem; padding: .6rem 1rem 1.5rem; border-top: 1px solid #c8c8c8;
         color: var(--grey); font-size: .75rem; }
@media (max-width: 40rem) {
  body { font-size: 14px; }
  h1 { font-size: 1.3rem; }
  main, header, footer { padding-left: .6rem; padding-right: .6rem; }
}
@media print { .scroll { overflow: visible; } }
"""


def _e(text: str) -> str:
    return html.escape(text, quote=True)


def svg_text(pic: Picture, width_in: float, salt: str) -> str:
    """The picture drawn into a new figure, as an inline ``<svg>`` element."""
    import matplotlib
    from matplotlib.figure import Figure

    with matplotlib.rc_context({"svg.fonttype": "path", "svg.hashsalt": salt}):
        fig = Figure(figsize=(width_in, width_in * pic.aspect), layout="constrained")
        pic.draw(fig)
        settle_layout(fig)
        buf = io.StringIO()
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
    text = buf.getvalue()
    text = text[text.index("<svg"):]
    # the title and namespace stay; the XML prolog, DOCTYPE and comments go
    return re.sub(r"<!--.*?-->", "", text, flags=re.DOTALL).strip()


def _facts(b: Facts) -> str:
    rows = "".join(f"<tr><th scope=\"row\">{_e(k)}</th><td>{_e(v)}</td></tr>" for k, v in b.rows)
    return f"<h3>{_e(b.title)}</h3><table class=\"facts\"><tbody>{rows}</tbody></table>"


def _header_row(row) -> str:
    cells = []
    for c in row:
        text, span = (c, 1) if isinstance(c, str) else (str(c[0]), int(c[1]))
        attr = f" colspan=\"{span}\"" if span > 1 else ""
        cells.append(f"<th scope=\"col\"{attr}>{_e(text)}</th>")
    return "<tr>" + "".join(cells) + "</tr>"


def _table(b: Table) -> str:
    head = "".join(_header_row(r) for r in b.header)
    body = "".join("<tr><th scope=\"row\">" + _e(r[0]) + "</th>"
                   + "".join(f"<td>{_e(c)}</td>" for c in r[1:]) + "</tr>" for r in b.rows)
    note = f"<p class=\"note\">{_e(b.note)}</p>" if b.note else ""
    return (f"<h3>{_e(b.title)}</h3><div class=\"scroll\"><table class=\"data\"><thead>{head}"
            f"</thead><tbody>{body}</tbody></table></div>{note}")


def _notes(b: Notes) -> str:
    items = "".join(f"<li>{_e(x)}</li>" for x in b.lines)
    return f"<h3>{_e(b.title)}</h3><ul>{items}</ul>"


def _block(b, index: int) -> str:
    if isinstance(b, Facts):
        inner = _facts(b)
    elif isinstance(b, Table):
        inner = _table(b)
    elif isinstance(b, Notes):
        inner = _notes(b)
    else:
        svg = svg_text(b, PICTURE_WIDTH_IN * b.width, f"luxkit-{index}")
        note = f"<p class=\"note\">{_e(b.note)}</p>" if b.note else ""
        inner = (f"<figure><h3>{_e(b.title)}</h3>{svg}{note}</figure>")
    basis = f"{100.0 * b.width - 3:.0f}%" if b.width < 1 else "100%"
    return f"<div class=\"block\" style=\"--w: {basis}\">{inner}</div>"


def html_text(doc: Sheet) -> str:
    """The whole sheet as one HTML document (UTF-8 text)."""
    parts = []
    k = 0
    for sec in doc.sections:
        blocks = []
        for b in sec.blocks:
            blocks.append(_block(b, k))
            k += 1
        parts.append(f"<section><h2>{_e(sec.title)}</h2><div class=\"row\">{''.join(blocks)}"
                     "</div></section>")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            f"<meta name=\"generator\" content=\"luxkit {_e(doc.version)}\">"
            f"<title>{_e(doc.title)} - {_e(doc.kind)}</title><style>{_CSS}</style>"
            f"</head><body><header><h1>{_e(doc.title)}</h1><p>{_e(doc.subtitle)}</p></header>"
            f"<main>{''.join(parts)}</main><footer>{_e(doc.footer)}</footer></body></html>\n")

"""Safe XML reading for the XML-based formats (TM-33, GLDF's product.xml).

What this module guards against, and how:

- **entity expansion** ("billion laughs", external entities): a document
  type declaration has no use in TM-33 or GLDF, so any ``<!DOCTYPE`` (and with
  it every ``<!ENTITY``) is refused by expat's own DOCTYPE handler before a
  single entity is declared. This needs no third-party package (defusedxml
  would do the same by wrapping the same expat handlers) and it works for
  every encoding expat understands, which a byte search would not;
- **huge inputs**: files are read through :func:`read_capped` (the size cap);
  the element tree is bounded by the input size, and nesting deeper than
  :data:`MAX_DEPTH` is refused, so no code that walks the tree can recurse
  without bound;
- **positions**: expat reports the line and column of every start tag, kept
  per element, so every error says ``FILE:LINE:COL`` and names the element
  path (``IESTM33-22/Emitter[2]/LuminousData``).

Only this module builds :class:`~luxkit.errors.ParseError` for XML inputs
(as :mod:`luxkit.formats._tokens` does for text formats).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from xml.parsers import expat

from .._input import read_input_bytes
from ..errors import ParseError, ParseWarning
from ._tokens import decode

__all__ = ["XmlDocument", "parse_xml", "read_capped", "MAX_DEPTH", "local_name"]

#: Deepest element nesting accepted (TM-33 and GLDF need fewer than 12 levels).
MAX_DEPTH = 64
#: Default size cap of an XML input, bytes (as luxkit's text inputs).
MAX_XML_BYTES = 64 * 2 ** 20


def read_capped(path: str | Path, *, what: str = "an XML file",
                max_bytes: int | None = None) -> bytes:
    """The bytes of ``path``, refusing a file over ``max_bytes`` (default 64 MB).

    The single place XML inputs are read: :func:`luxkit._input.read_input_bytes`
    with the XML defaults.

    >>> read_capped("/nonexistent.xml")
    Traceback (most recent call last):
    ...
    luxkit.errors.InputError: /nonexistent.xml: no such file
    """
    return read_input_bytes(path, what=what, max_bytes=max_bytes)


def local_name(tag: str) -> str:
    """The tag without a ``{namespace}`` prefix.

    >>> local_name("{http://x}Root"), local_name("Root")
    ('Root', 'Root')
    """
    return tag.rsplit("}", 1)[-1] if tag.startswith("{") else tag


class XmlDocument:
    """A parsed XML document: the element tree plus the position of every element.

    Attributes
    ----------
    root : xml.etree.ElementTree.Element
    source : str
        Name used in messages.
    warnings : list of ParseWarning
        Filled by the format readers (:meth:`warn`).
    """

    def __init__(self, root: ET.Element, positions: dict, parents: dict, lines: list[str],
                 source: str):
        self.root = root
        self.source = source
        self._positions = positions
        self._parents = parents
        self._lines = lines
        self.warnings: list[ParseWarning] = []

    def position(self, elem: ET.Element | None) -> tuple[int, int]:
        """1-based (line, column) of an element's start tag, (0, 0) if unknown."""
        return self._positions.get(id(elem), (0, 0)) if elem is not None else (0, 0)

    def path(self, elem: ET.Element | None) -> str:
        """``Root/Child[2]/Leaf``: the element's path, with an index where siblings repeat."""
        parts = []
        while elem is not None:
            parent = self._parents.get(id(elem))
            name = local_name(elem.tag)
            if parent is not None:
                same = [c for c in parent if c.tag == elem.tag]
                if len(same) > 1:
                    name += f"[{next(i for i, c in enumerate(same) if c is elem) + 1}]"
            parts.append(name)
            elem = parent
        return "/".join(reversed(parts))

    def error(self, elem: ET.Element | None, message: str) -> ParseError:
        """A ParseError at ``elem`` whose message names the element path."""
        line, col = self.position(elem)
        where = f"{self.path(elem)}: " if elem is not None else ""
        text = self._lines[line - 1] if 0 < line <= len(self._lines) else ""
        return ParseError(f"{where}{message}", self.source, line, col, text)

    def warn(self, elem: ET.Element | None, message: str) -> None:
        line, col = self.position(elem)
        where = f"{self.path(elem)}: " if elem is not None else ""
        self.warnings.append(ParseWarning(f"{where}{message}", self.source, line, col))


def _text_lines(data: bytes | str) -> list[str]:
    if isinstance(data, str):
        text = data
    else:
        text = decode(data[:4 * 2 ** 20] if len(data) > 4 * 2 ** 20 else data)[0]
    return text.splitlines()


def parse_xml(data: bytes | str, *, source: str = "<string>", what: str = "an XML document"
              ) -> XmlDocument:
    """Parse XML bytes (or text) into an :class:`XmlDocument`, refusing any DOCTYPE.

    Raises
    ------
    ParseError
        Not well-formed XML (with expat's line and column), a DOCTYPE or entity
        declaration, or nesting deeper than :data:`MAX_DEPTH`.

    Examples
    --------
    >>> doc = parse_xml(b"<a>\\n  <b x='1'/>\\n</a>")
    >>> b = doc.root[0]
    >>> doc.position(b), doc.path(b)
    ((2, 3), 'a/b')
    >>> parse_xml('<!DOCTYPE a [<!ENTITY x "y">]><a>&x;</a>', source="t.xml")
    Traceback (most recent call last):
    ...
    luxkit.errors.ParseError: t.xml:1:13: expected an XML document without a DOCTYPE (entity declarations are refused), found <!DOCTYPE a>
        <!DOCTYPE a [<!ENTITY x "y">]><a>&x;</a>
                    ^
    """
    parser = expat.ParserCreate()
    builder = ET.TreeBuilder()
    positions: dict[int, tuple[int, int]] = {}
    parents: dict[int, ET.Element] = {}
    stack: list[ET.Element] = []

    class _Refused(Exception):
        pass

    refusal: list[tuple[str, int, int]] = []

    def refuse(message: str) -> None:
        refusal.append((message, parser.CurrentLineNumber, parser.CurrentColumnNumber + 1))
        raise _Refused

    def start(tag, attrs):
        if len(stack) >= MAX_DEPTH:
            refuse(f"expected at most {MAX_DEPTH} nested elements, found deeper nesting "
                   f"at <{tag}>")
        elem = builder.start(tag, attrs)
        positions[id(elem)] = (parser.CurrentLineNumber, parser.CurrentColumnNumber + 1)
        if stack:
            parents[id(elem)] = stack[-1]
        stack.append(elem)

    def end(tag):
        builder.end(tag)
        stack.pop()

    def doctype(name, *args):
        refuse(f"expected {what} without a DOCTYPE (entity declarations are refused), "
               f"found <!DOCTYPE {name}>")

    def entity(name, *args):
        refuse(f"expected {what} without entity declarations, found <!ENTITY {name}>")

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = builder.data
    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = entity
    parser.buffer_text = True
    parser.ordered_attributes = False
    try:
        if isinstance(data, str):
            parser.Parse(data.encode("utf-8") if not data.lstrip().startswith("<?xml")
                         else _reencode(data), True)
        else:
            parser.Parse(data, True)
        root = builder.close()
    except _Refused:
        message, line, col = refusal[0]
        raise _error(message, source, line, col, data) from None
    except expat.ExpatError as exc:
        reason = expat.errors.messages.get(exc.code, str(exc)) if exc.code else str(exc)
        raise _error(f"expected well-formed XML ({what}), found: {reason}", source,
                     exc.lineno, exc.offset + 1, data) from None
    except (ValueError, LookupError, AssertionError, RecursionError) as exc:
        raise _error(f"expected {what}, found unreadable XML ({exc})", source, 0, 0,
                     data) from None
    if root is None:
        raise _error(f"expected {what}, found no root element", source, 0, 0, data)
    return XmlDocument(root, positions, parents, _text_lines(data), source)


def _reencode(text: str) -> bytes:
    """Text with an XML declaration: drop the declared encoding (the text is already decoded)."""
    end = text.find("?>")
    head = text[:end]
    import re

    head = re.sub(r"""\s+encoding\s*=\s*(['"]).*?\1""", "", head)
    return (head + text[end:]).encode("utf-8")


def _error(message: str, source: str, line: int, col: int, data) -> ParseError:
    lines = _text_lines(data) if line else []
    text = lines[line - 1] if 0 < line <= len(lines) else ""
    return ParseError(message, source, line, col, text)

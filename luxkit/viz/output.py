"""Saving a picture atomically, and showing one in a window."""

from __future__ import annotations

import io
from pathlib import Path

from .._io import atomic_output
from ..errors import InputError
from ._three_d import has_display


_FIGURE_FORMATS = ("png", "svg", "pdf")
_PLOTTER_FORMATS = ("png",)


def _is_plotter(picture) -> bool:
    return hasattr(picture, "screenshot") and hasattr(picture, "render")


def check_output_path(path, *, three_d: bool) -> str:
    """The format (``"png"``, ``"svg"``, ``"pdf"``) of an output path, or InputError.

    3-D pictures (plotters) are PNG only; figures may be PNG, SVG or PDF.

    >>> check_output_path("polar.SVG", three_d=False)
    'svg'
    """
    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    allowed = _PLOTTER_FORMATS if three_d else _FIGURE_FORMATS
    if fmt not in allowed:
        what = "3-D pictures" if three_d else "figures"
        raise InputError(f"{path.name}: {what} can be written as "
                         f"{', '.join('.' + a for a in allowed)}; found "
                         f"{'.' + fmt if fmt else 'no suffix'}")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"{path}: folder {folder} does not exist")
    return fmt


def save(picture, path, *, close: bool = True) -> Path:
    """Write a picture atomically (temporary file, then rename).

    Figures are written as PNG, SVG or PDF (from the suffix); plotters as PNG.

    Parameters
    ----------
    picture : matplotlib.figure.Figure or pyvista.Plotter
    path : str or Path
    close : bool
        Close a plotter after writing (frees its render window).

    Returns
    -------
    Path
        The path written.
    """
    path = Path(path)
    plotter = _is_plotter(picture)
    fmt = check_output_path(path, three_d=plotter)
    with atomic_output(path) as tmp:
        if plotter:  # pyvista picks the format from a file name's suffix: give it a buffer
            buf = io.BytesIO()
            picture.screenshot(buf)
            Path(tmp).write_bytes(buf.getvalue())
            if close:
                picture.close()
        else:
            picture.savefig(tmp, format=fmt, dpi=picture.dpi,
                            metadata={"Software": None} if fmt == "png" else None)
    return path


def show(picture) -> None:
    """Open an interactive window on the picture (needs a display)."""
    if not has_display():
        raise InputError("an interactive window needs a display (DISPLAY is not set); write "
                         "a picture with -o instead")
    if _is_plotter(picture):
        picture.show()
        return
    import matplotlib.pyplot as plt

    holder = plt.figure()
    manager = holder.canvas.manager
    manager.canvas.figure = picture
    picture.set_canvas(manager.canvas)
    plt.show()

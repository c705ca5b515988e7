"""The pyvista plumbing of the 3-D pictures: the off-screen plotter, cameras that fit
what they show, colour bars.

Off-screen 3-D rendering uses VTK's EGL (or OSMesa) fallback when there is no X
display; nothing else is needed on a machine with Mesa's EGL libraries.
"""

from __future__ import annotations

import os
import sys

import numpy as np

from ..errors import InputError
from ._common import check_size


def has_display() -> bool:
    if sys.platform.startswith("linux") or "bsd" in sys.platform:
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def pyvista_module():
    try:
        import pyvista
    except ImportError:  # pragma: no cover - pyvista is a dependency
        raise InputError("3-D pictures need pyvista (pip install pyvista)") from None
    return pyvista


def _prefer_egl() -> None:
    """Without an X display, let VTK open EGL directly (not X first, with a warning).

    Only when ``libEGL`` is present and the user has not chosen a window class.
    """
    if has_display() or not sys.platform.startswith("linux"):
        return
    if "VTK_DEFAULT_OPENGL_WINDOW" in os.environ:
        return
    import ctypes.util

    if ctypes.util.find_library("EGL"):
        os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = "vtkEGLRenderWindow"


def new_plotter(size_px, off_screen, *, shape=(1, 1)):
    w, h, _ = check_size(size_px, 100)
    if off_screen is None:
        off_screen = True
    if not off_screen and not has_display():
        raise InputError("an interactive window needs a display (DISPLAY is not set); write "
                         "a picture with -o instead")
    _prefer_egl()
    pv = pyvista_module()
    plotter = pv.Plotter(off_screen=bool(off_screen), window_size=(w, h), shape=shape,
                         border=False)
    plotter.set_background("white", all_renderers=True)
    return plotter


def attach_info(plotter, info: dict) -> None:
    """Set ``plotter.luxkit_info`` (pyvista >= 0.45 refuses plain new attributes)."""
    pv = pyvista_module()
    setter = getattr(pv, "set_new_attribute", None)
    if setter is not None:
        setter(plotter, "luxkit_info", info)
    else:  # pragma: no cover - older pyvista
        plotter.luxkit_info = info


def view_basis(view, up):
    """(back, up, right) unit vectors of a camera looking along ``-view`` with ``up`` up."""
    back = np.asarray(view, dtype=float)
    back = back / np.linalg.norm(back)
    up = np.asarray(up, dtype=float)
    up = up - np.dot(up, back) * back
    up = up / np.linalg.norm(up)
    return back, up, np.cross(up, back)


def fit_camera(plotter, points, *, view, up, window=(0.0, 0.0, 1.0, 1.0),
                margin: float = 1.08, parallel_half: float = 0.0) -> float:
    """Look along ``-view`` at ``points`` so they fill ``window`` of the active view.

    ``window`` is (left, bottom, right, top) in fractions of the view (the
    picture, or the active subplot's part of it); the rest is left to titles and
    colour bars. The fit is computed in the camera's own axes (tighter than
    VTK's bounding sphere) with a margin for perspective; a camera in parallel
    projection gets the scale that fits, or ``parallel_half`` (half the view's
    height in world units) when that is larger (several views at one scale).
    Returns that half height (0 in perspective).
    """
    cam = plotter.camera
    back, up, right = view_basis(view, up)
    pts = np.asarray(points, dtype=float)
    u, v, w = pts @ right, pts @ up, pts @ back
    win_w, win_h = window[2] - window[0], window[3] - window[1]
    x0, y0, x1, y1 = plotter.renderer.GetViewport()
    width, height = plotter.window_size
    aspect = (x1 - x0) * width / ((y1 - y0) * height)
    if cam.parallel_projection:
        half = _fit_parallel(cam, u, v, w, (back, up, right), window, aspect,
                             max(margin * _parallel_half(u, v, window, aspect), parallel_half))
        plotter.reset_camera_clipping_range()
        return half
    t = np.tan(np.radians(cam.view_angle / 2.0))
    # start from the orthographic fit, then correct for perspective a few times
    cu, cv, cw = 0.5 * (u.max() + u.min()), 0.5 * (v.max() + v.min()), 0.5 * (w.max() + w.min())
    half = max(0.5 * (v.max() - v.min()) / win_h, 0.5 * (u.max() - u.min()) / win_w / aspect,
               1e-12) * margin
    distance = half / t + (w.max() - cw)
    for _ in range(8):
        depth = np.maximum(distance - (w - cw), 1e-9 * distance)
        # normalised picture coordinates: vertical -1..1, horizontal -aspect..aspect
        pu = (u - cu) / (depth * t)
        pv = (v - cv) / (depth * t)
        need_v = (pv.max() - pv.min()) / (2.0 * win_h)
        need_u = (pu.max() - pu.min()) / (2.0 * win_w * aspect)
        scale = max(need_v, need_u, 1e-12) * margin
        # shift so the points' picture box sits in the window
        target_u = (0.5 * (window[0] + window[2]) - 0.5) * 2.0 * aspect
        target_v = (0.5 * (window[1] + window[3]) - 0.5) * 2.0
        cu += (0.5 * (pu.max() + pu.min()) - target_u * scale) * distance * t
        cv += (0.5 * (pv.max() + pv.min()) - target_v * scale) * distance * t
        distance *= scale
    focal = cu * right + cv * up + cw * back
    cam.focal_point = tuple(focal)
    cam.position = tuple(focal + distance * back)
    cam.up = tuple(up)
    plotter.reset_camera_clipping_range()
    return 0.0


def _parallel_half(u, v, window, aspect: float) -> float:
    """Half the view's height (world units) that holds points (u, v) in ``window``."""
    win_w, win_h = window[2] - window[0], window[3] - window[1]
    return max(0.5 * (v.max() - v.min()) / win_h, 0.5 * (u.max() - u.min()) / win_w / aspect,
               1e-12)


def _fit_parallel(cam, u, v, w, axes, window, aspect, half) -> float:
    """:func:`fit_camera` for a camera in parallel projection (u, v, w: camera axes)."""
    back, up, right = axes
    cu = 0.5 * (u.max() + u.min()) - (0.5 * (window[0] + window[2]) - 0.5) * 2 * aspect * half
    cv = 0.5 * (v.max() + v.min()) - (0.5 * (window[1] + window[3]) - 0.5) * 2 * half
    focal = cu * right + cv * up + 0.5 * (w.max() + w.min()) * back
    cam.focal_point = tuple(focal)
    cam.position = tuple(focal + (4.0 * half + (w.max() - w.min())) * back)
    cam.up = tuple(up)
    cam.parallel_scale = half
    return half


def space_bar_titles(plotter) -> None:
    """Lift each colour bar's title a line above its tick labels (VTK sets them touching);
    the bars keep their names in ``plotter.scalar_bars``."""
    for bar in plotter.scalar_bars.values():
        title = bar.GetTitle()
        if not title.endswith("\n "):
            bar.SetTitle(title + "\n ")


def scalar_bar_args(title: str, **extra) -> dict:
    args = dict(title=title, color="black", vertical=False, position_x=0.2, position_y=0.03,
                width=0.6, height=0.07, title_font_size=16, label_font_size=14,
                n_labels=6, fmt="%.5g", shadow=False, font_family="arial")
    args.update(extra)
    return args

"""Texture layouts: which direction each texel of a light profile stands for.

All directions here are in the **luxkit luminaire frame** (:mod:`luxkit.geometry`: z up,
nadir -z, C0 along +x, C90 along +y). A renderer convention
(:mod:`luxkit.texture.conventions`) picks a layout and says where these axes go in the
renderer's own light frame; the layouts only fix the texel grid:

``"1d"``
    ``(n,)``: texel i at gamma = (i + 1/2) 180/n degrees from nadir (texel centres, as a
    renderer's linear filter reads them: u = gamma / 180).
``"equirect"``
    ``(h, w)`` with h = w/2: row r at gamma = (r + 1/2) 180/h (row 0 next to nadir),
    column k at C = (k + 1/2) 360/w (column 0 next to C0); the gamma x C table.
``"octahedral"``
    ``(n, n)``: Clarberg's equal-area octahedral map (the one pbrt-v4's
    ``EqualAreaSquareToSphere`` inverts): every texel covers 4 pi / n^2 sr. Texel
    (row r, column k) is the point (u, v) = ((k + 1/2)/n, (r + 1/2)/n) of the square;
    the inner diamond is the hemisphere z > 0 (up), the four corners the nadir.
``"cube"``
    ``(6, n, n)``: the faces +X, -X, +Y, -Y, +Z, -Z of an OpenGL cube map (OpenGL 4.6
    section 8.13, table 8.19: major axis, then s and t from the other two), row = t,
    column = s.

Each layout gives the texel directions, each texel's solid angle (exact) and the texel
coordinates of any direction (for sampling a texture back). Conventions that flip or
transpose a layout (Blender's equirectangular image, Unreal's gamma x C transposed) do
that on the array, not here.
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from ..errors import InputError
from ..geometry import direction_from_c_gamma

__all__ = ["Layout", "LAYOUTS", "layout", "MAX_TEXELS", "octahedral_direction",
           "octahedral_uv", "cube_face_directions", "cube_face_uv", "texel_count"]

#: Most texels a light profile may hold (16.7 M: a 4096 x 4096 octahedral map, or
#: 5792 x 2896 gamma x C); more is refused (raise it here for a bigger texture).
MAX_TEXELS = 1 << 24


class Layout(NamedTuple):
    """One texel grid: its shape for a size, texel directions, solid angles, coordinates.

    Attributes
    ----------
    name : str
    default_size : int
    shape : callable(size) -> tuple of int
    directions : callable(shape) -> (shape + (3,)) float
        Unit texel directions in luxkit's luminaire frame.
    solid_angles_sr : callable(shape) -> (shape) float
    text : str
        The layout in words.
    """

    name: str
    default_size: int
    shape: Callable[[int], tuple[int, ...]]
    directions: Callable[[tuple[int, ...]], np.ndarray]   # shape + (3,), luxkit frame
    solid_angles_sr: Callable[[tuple[int, ...]], np.ndarray]
    text: str


def _centres(n: int) -> np.ndarray:
    return (np.arange(n) + 0.5) / n


# -- 1-D and gamma x C ------------------------------------------------------------------

def _band_sr(n_gamma: int) -> np.ndarray:
    """Solid angle of each gamma band of n_gamma equal steps over 0..180 (whole circle)."""
    edges = np.radians(np.linspace(0.0, 180.0, n_gamma + 1))
    return 2 * np.pi * (np.cos(edges[:-1]) - np.cos(edges[1:]))


def _profile_directions(shape) -> np.ndarray:
    gamma = _centres(shape[0]) * 180.0
    return direction_from_c_gamma(0.0, gamma)


def _equirect_directions(shape) -> np.ndarray:
    h, w = shape
    gamma = _centres(h) * 180.0
    c = _centres(w) * 360.0
    return direction_from_c_gamma(c[None, :], gamma[:, None])


def _equirect_sr(shape) -> np.ndarray:
    h, w = shape
    return np.repeat((_band_sr(h) / w)[:, None], w, axis=1)


# -- octahedral (equal area) ------------------------------------------------------------

def octahedral_direction(u, v) -> np.ndarray:
    """Unit vectors (..., 3) of points (u, v) in [0, 1]^2 of the equal-area octahedral square.

    Clarberg's mapping, as pbrt-v4's ``EqualAreaSquareToSphere``: the distance r from
    the square's border diagonal sets z = +-(1 - r^2), the position along it the azimuth.

    >>> octahedral_direction(0.5, 0.5).round(12).tolist()
    [0.0, 0.0, 1.0]
    >>> (octahedral_direction(0.0, 0.0).round(12) + 0.0).tolist()
    [0.0, 0.0, -1.0]
    """
    a = 2.0 * np.asarray(u, dtype=float) - 1.0
    b = 2.0 * np.asarray(v, dtype=float) - 1.0
    signed = 1.0 - (np.abs(a) + np.abs(b))
    r = 1.0 - np.abs(signed)
    with np.errstate(invalid="ignore", divide="ignore"):
        phi = np.where(r == 0, 1.0, (np.abs(b) - np.abs(a)) / np.where(r == 0, 1.0, r) + 1.0)
    phi = phi * np.pi / 4
    z = np.copysign(1.0 - r * r, signed)
    s = r * np.sqrt(np.clip(2.0 - r * r, 0.0, None))
    x = np.copysign(np.cos(phi), a) * s
    y = np.copysign(np.sin(phi), b) * s
    return np.stack(np.broadcast_arrays(x, y, z), axis=-1)


def octahedral_uv(d) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) in [0, 1]^2 of unit vectors (..., 3): the inverse of :func:`octahedral_direction`.

    pbrt-v4's ``EqualAreaSphereToSquare`` computes the same with a polynomial for
    atan; this uses atan itself.

    >>> [round(float(t), 12) for t in octahedral_uv([0.0, 0.0, 1.0])]
    [0.5, 0.5]
    """
    d = np.asarray(d, dtype=float)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    x, y, z = np.abs(d[..., 0]), np.abs(d[..., 1]), np.abs(d[..., 2])
    r = np.sqrt(np.clip(1.0 - z, 0.0, None))
    a, b = np.maximum(x, y), np.minimum(x, y)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(a == 0, 0.0, b / np.where(a == 0, 1.0, a))
    phi = np.arctan(t) * 2.0 / np.pi
    phi = np.where(x < y, 1.0 - phi, phi)
    v = phi * r
    u = r - v
    lower = d[..., 2] < 0
    u, v = np.where(lower, 1.0 - v, u), np.where(lower, 1.0 - u, v)
    u = np.copysign(u, d[..., 0])
    v = np.copysign(v, d[..., 1])
    return 0.5 * (u + 1.0), 0.5 * (v + 1.0)


def _octahedral_directions(shape) -> np.ndarray:
    n = shape[0]
    c = _centres(n)
    return octahedral_direction(c[None, :], c[:, None])


def _octahedral_sr(shape) -> np.ndarray:
    return np.full(shape, 4 * np.pi / (shape[0] * shape[1]))


# -- cube map ---------------------------------------------------------------------------

#: Per face (+X, -X, +Y, -Y, +Z, -Z): the major axis (index, sign) and the directions of
#: s and t (OpenGL table 8.19): direction = major + sc * s_axis + tc * t_axis.
_FACES = (
    ((1, 0, 0), (0, 0, -1), (0, -1, 0)),
    ((-1, 0, 0), (0, 0, 1), (0, -1, 0)),
    ((0, 1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, -1)),
    ((0, 0, 1), (1, 0, 0), (0, -1, 0)),
    ((0, 0, -1), (-1, 0, 0), (0, -1, 0)),
)


def cube_face_directions(n: int) -> np.ndarray:
    """(6, n, n, 3) unit vectors of the texel centres of an OpenGL cube map's faces."""
    sc = 2.0 * _centres(n) - 1.0
    out = np.empty((6, n, n, 3))
    for k, (major, s_axis, t_axis) in enumerate(_FACES):
        v = (np.asarray(major, float)[None, None, :]
             + sc[None, :, None] * np.asarray(s_axis, float)[None, None, :]
             + sc[:, None, None] * np.asarray(t_axis, float)[None, None, :])
        out[k] = v / np.linalg.norm(v, axis=-1, keepdims=True)
    return out


def cube_face_uv(d) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(face, s, t) of vectors (..., 3): the face index (0..5) and s, t in [0, 1]."""
    d = np.asarray(d, dtype=float)
    axis = np.argmax(np.abs(d), axis=-1)
    major = np.take_along_axis(d, axis[..., None], axis=-1)[..., 0]
    face = 2 * axis + (major < 0)
    s = np.empty(d.shape[:-1])
    t = np.empty(d.shape[:-1])
    for k, (_, s_axis, t_axis) in enumerate(_FACES):
        on = face == k
        m = np.abs(major[on])
        s[on] = (d[on] @ np.asarray(s_axis, float) / m + 1.0) / 2.0
        t[on] = (d[on] @ np.asarray(t_axis, float) / m + 1.0) / 2.0
    return face, s, t


def _cube_sr(shape) -> np.ndarray:
    """Exact solid angle of each texel of a face (the same on all six)."""
    n = shape[1]
    e = np.linspace(-1.0, 1.0, n + 1)

    def corner(x, y):
        return np.arctan2(x * y, np.sqrt(x * x + y * y + 1.0))

    xa, ya = e[None, :-1], e[:-1, None]
    xb, yb = e[None, 1:], e[1:, None]
    face = corner(xb, yb) - corner(xa, yb) - corner(xb, ya) + corner(xa, ya)
    return np.repeat(face[None], 6, axis=0)


def _cube_directions(shape) -> np.ndarray:
    return cube_face_directions(shape[1])


LAYOUTS: dict[str, Layout] = {
    "1d": Layout("1d", 180, lambda n: (n,), _profile_directions,
                 lambda shape: _band_sr(shape[0]),
                 "1-D profile: texel i at gamma (i + 1/2) 180/n from nadir"),
    "equirect": Layout("equirect", 360, lambda n: (max(n // 2, 1), n), _equirect_directions,
                       _equirect_sr,
                       "gamma x C: row r at gamma (r + 1/2) 180/h from nadir, column k at "
                       "C (k + 1/2) 360/w"),
    "octahedral": Layout("octahedral", 256, lambda n: (n, n), _octahedral_directions,
                         _octahedral_sr,
                         "equal-area octahedral (Clarberg): texel (r, k) at (u, v) = "
                         "((k + 1/2)/n, (r + 1/2)/n), inner diamond = upper hemisphere"),
    "cube": Layout("cube", 64, lambda n: (6, n, n), _cube_directions, _cube_sr,
                   "OpenGL cube map faces +X -X +Y -Y +Z -Z (row t, column s)"),
}


def layout(name: str) -> Layout:
    """The :class:`Layout` called ``name``, or an InputError listing the layouts."""
    try:
        return LAYOUTS[name]
    except (KeyError, TypeError):
        raise InputError(f"layout must be one of {', '.join(LAYOUTS)}; found {name!r}") \
            from None


def texel_count(shape: tuple[int, ...]) -> int:
    """Texels of a shape, or an InputError naming :data:`MAX_TEXELS`."""
    n = int(np.prod(shape))
    if n > MAX_TEXELS:
        raise InputError(f"a texture of shape {shape} holds {n} texels, more than the "
                         f"limit luxkit.texture.layouts.MAX_TEXELS = {MAX_TEXELS}; "
                         "choose a smaller --size")
    return n

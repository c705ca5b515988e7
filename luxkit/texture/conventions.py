"""Renderer conventions: where a light profile's texels point in each renderer's light frame.

A convention names a renderer, the layouts it reads, its default normalisation, and the
direction of every texel of those layouts **in the luxkit luminaire frame** (z up, nadir
-z, C0 +x, C90 +y), worked out from the renderer's own lookup code and documentation:

``luxkit``
    The layouts of :mod:`luxkit.texture.layouts` as they are, in the luminaire frame.
``blender`` (Cycles)
    The light object's local axes are the luminaire's: a Blender light looks down its
    local -Z (nadir), C0 along local +X, C90 along +Y. The image is Cycles'
    equirectangular map of a direction (``direction_to_equirectangular``, range
    (-2 pi, pi, -pi, pi) in ``kernel/geom`` / ``util`` of Cycles): u = 1/2 - atan2(y, x)
    / 2 pi, v = 1 - acos(z) / pi, with v = 0 the bottom row of the image (so the top
    row is the zenith). Use it in the light's node tree: Texture Coordinate > Normal
    (object space; the Blender manual says it can be used on point and spot lights and
    follows the light's rotation) into an Environment Texture (Equirectangular).
``unreal``
    Unreal's light frame (left-handed: X forward, Y right, Z up): nadir goes to +X (the
    light's forward), C0 to -Y, C90 to -Z, C180 to +Y, C270 to +Z. Columns hold
    u = gamma / 180, rows (top row v = 0) v = C / 360: Unreal's light-profile lookup
    (``ComputeLightProfileMultiplier``: u = asin(dot(L, forward)) / pi + 1/2 and v =
    atan2(-L.z, -L.y) / 2 pi + 1/2 with L the unit vector from the lit point to the light
    in light space; "-Y represents 0/360 horizontal angle") and its IES import.
``three`` (three.js)
    ``IESSpotLight`` samples its ``iesMap`` at (acos(cos angle) / pi, 0), red channel:
    a 1-D profile in the angle from the spot's axis (position -> target), which is the
    nadir. Azimuth cannot be represented: the profile is the mean over C.
``pbrt`` (pbrt-v4 ``goniometric`` light)
    A square image in the equal-area octahedral map (``EqualAreaSphereToSquare`` of the
    light-space direction; a non-square image is refused). ``GoniometricLight::Create``
    swaps y and z of the light frame first, so the image's pole +z is the light frame's
    +y: luxkit's up (+z) goes to pbrt +y, C0 (+x) to +x, C90 (+y) to +z (pbrt's frame is
    left-handed, so this is the same physical frame), nadir to -y. The light's
    ``scale`` 1 gives the image values in candela (pbrt normalises its spectrum to 1
    nit), hence the default normalisation ``cd``.

Each convention has ``to_renderer``, the 3 x 3 matrix taking a luminaire-frame vector to
the renderer's light frame (for documentation and the tests; the textures are sampled in
the luminaire frame directly).
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from ..errors import InputError
from .layouts import LAYOUTS, Layout

__all__ = ["Convention", "CONVENTIONS", "convention", "texel_grid"]


class Convention(NamedTuple):
    """A renderer's reading of a light profile (see the module docstring).

    Attributes
    ----------
    name : str
    layouts : tuple of str
        The layouts it reads; the first is the default.
    normalisation : str
        Its default normalisation.
    to_renderer : (3, 3) float
        Luminaire frame -> the renderer's light frame.
    axes : str
        Where the luminaire's axes go, in words.
    how : str
        How to use the file in the renderer.
    grids : dict
        Layout -> (shape(size), directions(shape), solid_angles_sr(shape)) in the
        luminaire frame.
    """

    name: str
    layouts: tuple[str, ...]
    normalisation: str
    to_renderer: np.ndarray
    axes: str
    how: str
    grids: dict


def _blender_equirect_directions(shape) -> np.ndarray:
    """Cycles' equirectangular image: row 0 at the top (v = 1 - (r + 1/2)/h)."""
    h, w = shape
    theta = (np.arange(h) + 0.5) / h * np.pi             # from +Z: v = 1 - theta/pi
    u = (np.arange(w) + 0.5) / w
    phi = (0.5 - u) * 2 * np.pi                           # u = 1/2 - phi / 2pi
    st = np.sin(theta)[:, None]
    return np.stack(np.broadcast_arrays(st * np.cos(phi)[None, :],
                                        st * np.sin(phi)[None, :],
                                        np.cos(theta)[:, None]), axis=-1)


#: luminaire frame -> Unreal light frame: x -> -Y, y -> -Z, z -> -X (nadir -> +X).
_TO_UNREAL = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
#: luminaire frame -> pbrt light frame (y up): x -> x, y -> z, z -> y.
_TO_PBRT = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])


def _unreal_directions(shape) -> np.ndarray:
    """Rows v = C/360, columns u = gamma/180, from Unreal's lookup (light frame), then
    back to the luminaire frame."""
    h, w = shape
    gamma = (np.arange(w) + 0.5) / w * np.pi
    tangent = ((np.arange(h) + 0.5) / h - 0.5) * 2 * np.pi  # atan2(e_z, e_y), e = -L
    sg = np.sin(gamma)[None, :]
    e = np.stack(np.broadcast_arrays(np.cos(gamma)[None, :], sg * np.cos(tangent)[:, None],
                                     sg * np.sin(tangent)[:, None]), axis=-1)
    return e @ _TO_UNREAL      # row vectors: d = M^T e


def _unreal_sr(shape) -> np.ndarray:
    h, w = shape
    return np.repeat(LAYOUTS["equirect"].solid_angles_sr((w, 1))[:, 0][None, :] / h, h,
                     axis=0)


def _own(name: str) -> tuple[Callable, Callable, Callable]:
    lay: Layout = LAYOUTS[name]
    return lay.shape, lay.directions, lay.solid_angles_sr


CONVENTIONS: dict[str, Convention] = {
    "luxkit": Convention(
        "luxkit", ("equirect", "octahedral", "cube", "1d"), "max", np.eye(3),
        "luxkit luminaire frame: z up, nadir -z, C0 along +x, C90 along +y",
        "the layouts of luxkit.texture.layouts as described there",
        {name: _own(name) for name in LAYOUTS}),
    "blender": Convention(
        "blender", ("equirect",), "max", np.eye(3),
        "Blender light axes = luminaire axes: the light looks down local -Z (nadir), C0 "
        "along local +X, C90 along +Y",
        "light node tree: Texture Coordinate > Normal -> Environment Texture "
        "(Equirectangular, this image, colour space Non-Color) -> Emission strength; "
        "candela = pixel x pixel_to_cd",
        {"equirect": (LAYOUTS["equirect"].shape, _blender_equirect_directions,
                      LAYOUTS["equirect"].solid_angles_sr)}),
    "unreal": Convention(  # rows C (n), columns gamma (n/2): 1 degree each for n = 360
        "unreal", ("equirect",), "max", _TO_UNREAL,
        "Unreal light frame (X forward, Y right, Z up): nadir -> +X, C0 -> -Y, C90 -> -Z, "
        "C180 -> +Y, C270 -> +Z; columns u = gamma/180, rows v = C/360 (top row v = 0)",
        "import as the light's IES texture (sRGB off) with the light's intensity in "
        "candela = scale_to_cd (normalisation max)",
        {"equirect": (lambda n: (n, max(n // 2, 1)), _unreal_directions, _unreal_sr)}),
    "three": Convention(
        "three", ("1d",), "max", np.eye(3),
        "three.js IESSpotLight: the spot's axis (position -> target) is nadir; u = "
        "gamma/180; azimuth is not represented (mean over C)",
        "DataTexture (red channel, linear, LinearFilter) as IESSpotLight.iesMap with "
        "light.intensity = scale_to_cd candela",
        {"1d": _own("1d")}),
    "pbrt": Convention(
        "pbrt", ("octahedral",), "cd", _TO_PBRT,
        "pbrt-v4 goniometric light frame, +y up: luminaire up (+z) -> +y, C0 (+x) -> +x, "
        "C90 (+y) -> +z, nadir -> -y (pbrt is left-handed: the same physical frame)",
        'LightSource "goniometric" "string filename" "<this .exr>" "float scale" '
        "[scale_to_cd] in a frame with +y up",
        {"octahedral": _own("octahedral")}),
}


def convention(name: str) -> Convention:
    """The :class:`Convention` called ``name``, or an InputError listing them."""
    try:
        return CONVENTIONS[name]
    except (KeyError, TypeError):
        raise InputError(f"convention must be one of {', '.join(CONVENTIONS)}; found "
                         f"{name!r}") from None


def texel_grid(conv: Convention,
               layout_name: str | None) -> tuple[str, Callable, Callable, Callable]:
    """(layout name, shape(size), directions(shape), solid_angles_sr(shape)) of a
    convention's layout, directions in the luminaire frame.

    ``None`` picks the convention's default; a layout it does not read is an InputError
    that lists the ones it does.
    """
    name = conv.layouts[0] if layout_name is None else layout_name
    if name not in LAYOUTS:
        raise InputError(f"layout must be one of {', '.join(LAYOUTS)}; found {name!r}")
    if name not in conv.grids:
        raise InputError(f"the {conv.name} convention reads the layout "
                         f"{' or '.join(conv.layouts)}, not {name!r}")
    shape, directions, solid = conv.grids[name]
    return name, shape, directions, solid

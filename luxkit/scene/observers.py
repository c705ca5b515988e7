"""``[[observer]]`` tables: UGR at an eye (CIE 117)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..glare import reported_ugr, ugr_at_observer
from ..illuminance import Occluder
from ._tables import check_keys, fmt_value, read_number, read_numbers, read_string
from .results import SceneResult

if TYPE_CHECKING:
    from .model import Scene


#: The default eye height above z = 0 of an ``[[observer]]`` given by x, y (m): seated,
#: as CIE 117 / CIE 190 and EN 12464-1 take it.
SEATED_EYE_HEIGHT_M = 1.2


_OBSERVER_KEYS = {"name", "position", "view", "eye_height", "background_luminance"}


@dataclass(frozen=True)
class Observer:
    """An ``[[observer]]``: an eye, its line of sight and, optionally, L_b.

    ``position_m`` is the eye; ``view`` the line of sight (unit, horizontal);
    ``background_luminance_cd_m2`` the L_b given in the file (None: only
    interreflections can give it).
    """

    name: str
    position_m: np.ndarray
    view: np.ndarray
    background_luminance_cd_m2: float | None = None


@dataclass(frozen=True)
class ObserverUGR:
    """UGR at one observer (:func:`observer_glare`).

    ``background_source`` is ``"interreflections"`` (L_b = E_indirect / pi at
    the eye facing the view) or ``"given"`` (the file's ``background_luminance``);
    ``luminaires_seen`` the luminaires that entered the CIE 117 sum;
    ``luminaires_hidden`` those in the field whose line of sight a mesh blocks.
    """

    name: str
    position_m: np.ndarray
    view: np.ndarray
    ugr: float | None
    background_luminance_cd_m2: float
    background_source: str
    luminaires_seen: int
    luminaires_hidden: int = 0

    def as_dict(self) -> dict:
        return {"name": self.name, "position": [float(x) for x in self.position_m],
                "view": [float(x) for x in self.view],
                "ugr": None if self.ugr is None else reported_ugr(self.ugr, 2),
                "background_luminance_cd_m2": self.background_luminance_cd_m2,
                "background_source": self.background_source,
                "luminaires_seen": self.luminaires_seen,
                "luminaires_hidden": self.luminaires_hidden}


def observer_from_table(ctx, where: str, o: dict, k: int) -> Observer:
    """One ``[[observer]]`` table (see the module docstring)."""
    check_keys(ctx, where, o, _OBSERVER_KEYS, ("position", "view"))
    name = read_string(ctx, where, "name", o["name"]) if "name" in o else f"observer {k}"
    pos = o["position"]
    if isinstance(pos, list) and len(pos) == 2:
        z = (read_number(ctx, where, "eye_height", o["eye_height"], positive=True, high=1e7)
             if "eye_height" in o else SEATED_EYE_HEIGHT_M)
        eye = np.append(read_numbers(ctx, where, "position", pos, 2), z)
    elif "eye_height" in o:
        raise ctx.error(where, "give 'eye_height' with a 2-number 'position' (x, y), or the "
                               f"eye as a 3-number 'position', not both; found position = "
                               f"{fmt_value(pos)}")
    else:
        eye = read_numbers(ctx, where, "position", pos, 3)
    if np.max(np.abs(eye)) > 1e7:
        raise ctx.error(where, f"expected 'position' within +-1e7 m, found {fmt_value(pos)}")
    view = read_numbers(ctx, where, "view", o["view"], 3)
    flat = np.array([view[0], view[1], 0.0])
    if not np.hypot(flat[0], flat[1]) > 0:
        raise ctx.error(where, f"expected 'view' with a horizontal part (CIE 117 looks "
                               f"horizontally), found {fmt_value(o['view'])}")
    lb = (read_number(ctx, where, "background_luminance", o["background_luminance"], positive=True,
                  high=1e9) if "background_luminance" in o else None)
    return Observer(name, eye, flat / np.linalg.norm(flat), lb)


def _background(scene: Scene, obs: Observer, result) -> tuple[float, str]:
    """L_b at an observer: the file's value if given (it wins: an explicit value is never
    ignored), else from the solved interreflections."""
    sol = None if result is None else result.solution
    where = f"{scene.source}: [[observer]] {obs.name!r}"
    if obs.background_luminance_cd_m2 is not None:
        return obs.background_luminance_cd_m2, "given"
    if sol is not None:
        e = float(sol.indirect_illuminance(obs.position_m[None, :], obs.view[None, :])[0])
        if not e > 0:
            raise InputError(f"{where}: no interreflected light reaches the eye from the view "
                             "direction, so the background luminance is 0; UGR is undefined")
        return e / math.pi, "interreflections"
    raise InputError(f"{where}: needs 'background_luminance' (cd/m^2) when the "
                     "interreflections are not computed")


def observer_glare(scene: Scene, result: SceneResult | None = None, *,
                   shadows: bool = True) -> list[ObserverUGR]:
    """UGR (CIE 117) at each of the scene's observers.

    Every luminaire of the scene enters :func:`luxkit.glare.ugr_at_observer`
    (luminous area of its file projected towards the eye, its pose, flux and
    maintenance factor); those behind the eye, not above it or outside the
    Guth table's field are skipped, as CIE 117 says, and so are those the
    shadow-casting meshes hide: a face across the straight line from the eye
    to the luminaire (one ray to its position, as a shadow ray). L_b is the
    observer's ``background_luminance`` when the file
    gives one; otherwise E_indirect / pi, the interreflected illuminance at the
    eye on a vertical plane facing the view direction, from ``result``'s
    solved interreflections.

    Parameters
    ----------
    scene : Scene
    result : SceneResult, optional
        :meth:`Scene.compute`'s result (its ``solution`` gives L_b).
    shadows : bool
        Let the ``casts_shadows`` meshes hide luminaires (as
        :meth:`Scene.compute`'s ``shadows``).

    Returns
    -------
    list of ObserverUGR
        In the order of the ``[[observer]]`` tables.

    Raises
    ------
    InputError
        A luminaire without a luminous area, or no L_b for an observer.
    """
    out = []
    occ = Occluder(scene.occluders) if (shadows and scene.occluders and scene.observers) else None
    for obs in scene.observers:
        lb, source = _background(scene, obs, result)
        try:
            got = ugr_at_observer(obs.position_m, obs.view, scene.luminaires,
                                  background_luminance_cd_m2=lb, occluders=occ)
        except InputError as exc:
            raise InputError(f"{scene.source}: [[observer]] {obs.name!r}: {exc}") from None
        out.append(ObserverUGR(obs.name, obs.position_m, obs.view, got.ugr, lb, source,
                               got.counted, got.hidden))
    return out

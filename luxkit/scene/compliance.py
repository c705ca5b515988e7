"""Compliance: each requirement of a scene set against the computed value, pass or fail.

Where each :class:`~luxkit.scene.requirements.Requirement` value is checked:

- ``Em`` and ``U0``: the surface that names the requirement; for the scene's own
  ``requirement``, its task areas (the ``over = "room"`` work planes, else
  :meth:`~luxkit.scene.Scene.reference_surfaces`). Em passes when the computed Eavg
  (maintained: the maintenance factor applied) is at least Em, U0 when Emin / Eavg
  is at least U0, both over the points counted (points inside objects left out).
- ``Ez``: the surface itself, which must be cylindrical; for the scene, every
  cylindrical surface.
- ``Em_wall``, ``U0_wall``, ``Em_ceiling``, ``U0_ceiling``: the ``part = "walls"`` /
  ``"ceiling"`` surfaces (of the surface's room when the requirement sits on a surface
  over or of a room).
- ``UGR_L``: the highest UGR of the ``[[observer]]`` eyes (CIE 117); it passes when
  that is at most UGR_L. Without observers the check says so and neither passes nor
  fails.
- ``Ra``: the lowest Ra of the luminaires (a ``[[luminaire]]``'s ``ra``, else its
  file's lamp data when that gives a number); a luminaire without one leaves the
  check open.

A check whose computed value is missing has ``passed`` None and a ``note`` saying why.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..glare import reported_ugr
from .requirements import Requirement

if TYPE_CHECKING:
    from .model import Scene
    from .results import SceneResult

#: Requirement fields: (quantity as reported, "min" or "max").
QUANTITIES = {"em_lx": ("Em", "min"), "u0": ("U0", "min"), "ez_lx": ("Ez", "min"),
              "em_wall_lx": ("Em,wall", "min"), "u0_wall": ("U0,wall", "min"),
              "em_ceiling_lx": ("Em,ceiling", "min"), "u0_ceiling": ("U0,ceiling", "min"),
              "ugr_l": ("UGR", "max"), "ra": ("Ra", "min")}


@dataclass(frozen=True)
class ComplianceCheck:
    """One requirement against its computed value.

    ``limit`` is ``"min"`` (the value must be at least ``required``) or ``"max"`` (at
    most: UGR); ``passed`` None when the value could not be computed (``note`` says
    why); ``source`` where the required value came from.
    """

    subject: str
    quantity: str
    required: float
    computed: float | None
    limit: str
    passed: bool | None
    source: str
    note: str = ""

    def as_dict(self) -> dict:
        computed: float | str | None = self.computed
        if self.quantity == "UGR" and self.computed is not None:
            computed = reported_ugr(self.computed, 2)  # "< 10" below the scale, never negative
        return {"subject": self.subject, "quantity": self.quantity,
                "required": self.required, "computed": computed, "limit": self.limit,
                "passed": self.passed, "source": self.source, "note": self.note}


def _check(subject: str, field_name: str, req: Requirement, computed, note: str = ""
           ) -> ComplianceCheck:
    quantity, limit = QUANTITIES[field_name]
    required = getattr(req, field_name)
    if computed is None or computed != computed:   # None or NaN
        passed = None
        note = note or "not computed"
        computed = None
    else:
        computed = float(computed)
        passed = computed >= required if limit == "min" else computed <= required
    return ComplianceCheck(subject, quantity, required, computed, limit, passed,
                           req.sources.get(field_name, "scene file"), note)


def _surface_checks(pairs, field_name: str, req: Requirement, missing: str) -> list:
    """One check per (surface, stats) pair of ``field_name``; one open check without any."""
    if not pairs:
        return [_check("-", field_name, req, None, missing)]
    stat = {"em_lx": "e_avg_lx", "ez_lx": "e_avg_lx", "em_wall_lx": "e_avg_lx",
            "em_ceiling_lx": "e_avg_lx", "u0": "u0", "u0_wall": "u0", "u0_ceiling": "u0"}
    return [_check(s.name, field_name, req, getattr(st, stat[field_name])) for s, st in pairs]


def _ugr_check(req: Requirement, glare, problem: str = "") -> ComplianceCheck:
    if problem:
        return _check("observers", "ugr_l", req, None, problem)
    if not glare:
        return _check("observers", "ugr_l", req, None,
                      "no [[observer]]: add one where the eyes are to compute UGR")
    values = [g.ugr for g in glare if g.ugr is not None]
    if not values:
        return _check("observers", "ugr_l", req, None,
                      "no luminaire in any observer's field of view")
    worst = max(glare, key=lambda g: -1e9 if g.ugr is None else g.ugr)
    return _check("observers", "ugr_l", req, max(values),
                  f"highest at {worst.name!r} of {len(glare)} observer(s)")


def _ra_check(req: Requirement, entries) -> ComplianceCheck:
    unknown = [e.name for e in entries if e.ra is None]
    if unknown or not entries:
        return _check("luminaires", "ra", req, None,
                      "Ra unknown for " + (", ".join(repr(n) for n in unknown) or "no luminaire")
                      + ": give ra = N in the [[luminaire]] table")
    worst = min(entries, key=lambda e: e.ra)
    return _check("luminaires", "ra", req, worst.ra, f"lowest: {worst.name!r}")


def requirement_checks(req: Requirement, *, planes, cylinders, walls, ceilings, glare,
                       entries, ugr_problem: str = "") -> list[ComplianceCheck]:
    """Every value ``req`` sets, checked where it applies (see the module docstring).

    ``planes``, ``cylinders``, ``walls``, ``ceilings``: (SceneSurface, SurfaceStats)
    pairs; ``glare`` the :class:`~luxkit.scene.ObserverUGR` list; ``entries`` the
    luminaire entries (their ``ra``); ``ugr_problem`` why UGR could not be computed.
    """
    out: list[ComplianceCheck] = []
    targets = {"em_lx": (planes, "no task area surface"),
               "u0": (planes, "no task area surface"),
               "ez_lx": (cylinders, "no cylindrical surface (mode = \"cylindrical\")"),
               "em_wall_lx": (walls, "no wall surface: add [[surface]] room = ..., "
                                     "part = \"walls\""),
               "u0_wall": (walls, "no wall surface: add [[surface]] room = ..., "
                                  "part = \"walls\""),
               "em_ceiling_lx": (ceilings, "no ceiling surface: add [[surface]] room = ..., "
                                           "part = \"ceiling\""),
               "u0_ceiling": (ceilings, "no ceiling surface: add [[surface]] room = ..., "
                                        "part = \"ceiling\"")}
    for name in req.given():
        if name == "ugr_l":
            out.append(_ugr_check(req, glare, ugr_problem))
        elif name == "ra":
            out.append(_ra_check(req, entries))
        else:
            pairs, missing = targets[name]
            out.extend(_surface_checks(pairs, name, req, missing))
    return out


def scene_compliance(scene: "Scene", result: "SceneResult", glare, ugr_problem: str = ""
                     ) -> list[ComplianceCheck]:
    """The checks of every surface's ``requirement`` and of the scene's own (``glare``:
    the observers' UGR; ``ugr_problem``: why it could not be computed)."""
    pairs = list(zip(result.surfaces, result.stats))

    def of(part: str, room: str = ""):
        return [(s, st) for s, st in pairs if s.part == part and (not room or s.room == room)]

    def cylinders():
        return [(s, st) for s, st in pairs if s.mode == "cylindrical"]

    out: list[ComplianceCheck] = []
    for s, st in pairs:
        if s.requirement is None:
            continue
        out.extend(requirement_checks(
            s.requirement, planes=[(s, st)], cylinders=[(s, st)], walls=of("walls", s.room),
            ceilings=of("ceiling", s.room), glare=glare, entries=scene.entries,
            ugr_problem=ugr_problem))
    if scene.requirement is not None:
        refs = scene.reference_surfaces()
        planes = of("plane") or [(s, st) for s, st in pairs if any(s is r for r in refs)]
        out.extend(requirement_checks(
            scene.requirement, planes=planes, cylinders=cylinders(), walls=of("walls"),
            ceilings=of("ceiling"), glare=glare, entries=scene.entries,
            ugr_problem=ugr_problem))
    return out

"""The maintenance factor as CIE 97:2005 composes it: MF = LLMF x LSF x LMF x RSMF.

CIE 97:2005 (Guide on the maintenance of indoor electric lighting systems) splits the
maintenance factor into the lamp lumen maintenance factor LLMF (the light source's flux
at the end of the interval over its initial flux), the lamp survival factor LSF (the
share still burning), the luminaire maintenance factor LMF (dirt in the luminaire: its
type, the room's environment, the cleaning interval) and the room surface maintenance
factor RSMF (dirt on the room's surfaces). A scene states the four in a table::

    [maintenance]
    llmf = 0.90          # e.g. the LED module's L90 at the planned hours
    lsf = 1.0            # failed modules replaced at once
    lmf = 0.89           # CIE 97 luminaire maintenance factor (type, environment, interval)
    rsmf = 0.94          # CIE 97 room surface maintenance factor
    sources = { lmf = "CIE 97:2005, luminaire type A, clean, 1 year", rsmf = "..." }

and the scene's maintenance factor is their product (:attr:`MaintenanceFactors.mf`),
reported with each factor and where it came from. luxkit does not ship CIE 97's
LMF and RSMF tables: their values could not be checked against a public copy, so a
factor read from them is the designer's entry, cited in ``sources``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import InputError

#: The factors of a ``[maintenance]`` table, in CIE 97's order.
FACTORS = ("llmf", "lsf", "lmf", "rsmf")


@dataclass(frozen=True)
class MaintenanceFactors:
    """LLMF, LSF, LMF and RSMF (each in (0, 1]) and their product :attr:`mf`.

    >>> m = MaintenanceFactors(0.9, 1.0, 0.89, 0.94)
    >>> round(m.mf, 6)
    0.75294
    """

    llmf: float
    lsf: float
    lmf: float
    rsmf: float
    sources: dict = field(default_factory=dict)

    @property
    def mf(self) -> float:
        return self.llmf * self.lsf * self.lmf * self.rsmf

    def as_dict(self) -> dict:
        return {"method": "CIE 97:2005: MF = LLMF x LSF x LMF x RSMF",
                **{k: getattr(self, k) for k in FACTORS}, "maintenance_factor": self.mf,
                "sources": dict(self.sources)}


def maintenance_of(table, where: str = "[maintenance]") -> MaintenanceFactors:
    """The :class:`MaintenanceFactors` of a scene file's ``[maintenance]`` table."""
    if not isinstance(table, dict):
        raise InputError(f"{where}: expected a table of llmf, lsf, lmf, rsmf, found {table!r}")
    unknown = sorted(set(table) - set(FACTORS) - {"sources"})
    if unknown:
        raise InputError(f"{where}: unknown key {unknown[0]!r} (valid: "
                         f"{', '.join(FACTORS)}, sources)")
    values = []
    for key in FACTORS:
        if key not in table:
            raise InputError(f"{where}: missing {key!r} (CIE 97 needs all four: "
                             f"{', '.join(FACTORS)})")
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                or not 0 < v <= 1:
            raise InputError(f"{where}: expected {key!r} > 0 and <= 1, found {v!r}")
        values.append(float(v))
    sources = table.get("sources", {})
    if not (isinstance(sources, dict) and set(sources) <= set(FACTORS)
            and all(isinstance(s, str) for s in sources.values())):
        raise InputError(f"{where}: expected 'sources' as a table of texts by factor "
                         f"({', '.join(FACTORS)}), found {sources!r}")
    llmf, lsf, lmf, rsmf = values
    return MaintenanceFactors(llmf, lsf, lmf, rsmf, sources=dict(sources))

"""Intact-stability criteria on a GZ curve, and the least constant added lever that passes them.

Sets (docs/criteria.md#criteria-sets):
- ``msa-small-workboat``: the thesis's five (UK MSA small workboats, chapter 11.1.3; = IMO 2008 IS
  Code A 2.2 without GM): area to 30 deg >= 0.055 m rad, to 40 deg >= 0.090, 30-40 deg >= 0.030,
  GZ >= 0.20 m at some heel >= 30 deg, heel of maximum GZ >= 25 deg.
- ``imo-is2008-general``: the same plus GM0 >= 0.15 m (MSC.267(85) A 2.2).
- ``mca-workboat-12b38``: the same plus GM0 >= 0.35 m (MCA Workboat Code ed. 3, 12B.3.8).
The flooding angle theta_f is not modelled: areas run to 40 deg. Areas are integrals of the
piecewise-linear interpolant of the curve (trapezoid, exact limits by interpolation).

Added lever (thesis eq. 4.5, GZ_new = GZ + GZ_added, constant in heel; GM0 unchanged): every area
grows by GZ_added times its width in rad and every GZ by GZ_added, while the heel of maximum GZ and
GM0 do not change, so the least lever is a closed-form maximum over the criteria.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gyrostab.models.errors import ParameterError


@dataclass(frozen=True)
class Criterion:
    """One criterion: ``kind`` is "area" (lo..hi deg), "gz_from" (max GZ at heels >= lo deg),
    "angle_of_max" or "gm0"; ``required`` in ``unit``."""

    name: str
    kind: str
    required: float
    unit: str
    lo_deg: float = 0.0
    hi_deg: float = 0.0
    text: str = ""

    def lever_coefficient(self) -> float:
        """d value / d GZ_added: width in rad for an area, 1 for a GZ, 0 otherwise."""
        if self.kind == "area":
            return math.radians(self.hi_deg - self.lo_deg)
        return 1.0 if self.kind == "gz_from" else 0.0


_FIVE = (
    Criterion("area_0_30", "area", 0.055, "m rad", 0, 30, "area under GZ to 30 deg"),
    Criterion("area_0_40", "area", 0.090, "m rad", 0, 40, "area under GZ to 40 deg"),
    Criterion("area_30_40", "area", 0.030, "m rad", 30, 40, "area under GZ from 30 to 40 deg"),
    Criterion("gz_at_30_or_more", "gz_from", 0.20, "m", 30, 0, "max GZ at a heel >= 30 deg"),
    Criterion("angle_of_max_gz", "angle_of_max", 25.0, "deg", text="heel of maximum GZ"),
)

#: Criteria set name -> tuple of :class:`Criterion`.
CRITERIA_SETS: dict[str, tuple[Criterion, ...]] = {
    "msa-small-workboat": _FIVE,
    "imo-is2008-general": _FIVE + (Criterion("gm0", "gm0", 0.15, "m", text="initial GM0"),),
    "mca-workboat-12b38": _FIVE + (Criterion("gm0", "gm0", 0.35, "m", text="initial GM0"),),
}


@dataclass(frozen=True)
class CriterionResult:
    """A criterion's value, required value, unit, margin (value - required) and pass."""

    name: str
    value: float
    required: float
    unit: str
    margin: float
    passed: bool

    def to_dict(self) -> dict:
        """The fields as a JSON-ready dict (``passed`` as ``pass``), in the criterion's unit."""
        return {"name": self.name, "value": self.value, "required": self.required,
                "unit": self.unit, "margin": self.margin, "pass": self.passed}


@dataclass(frozen=True)
class CriteriaReport:
    """All criteria of a set on one curve; ``passes`` if every one passes."""

    set_name: str
    gz_added_m: float
    criteria: tuple
    passes: bool

    def to_dict(self) -> dict:
        """The report as a JSON-ready dict: set name, GZ_added (m), each criterion, ``passes``."""
        return {"set": self.set_name, "gz_added_m": self.gz_added_m,
                "criteria": [c.to_dict() for c in self.criteria], "passes": self.passes}


def criteria_set(set_name: str) -> tuple[Criterion, ...]:
    """The criteria of ``set_name``; ParameterError("criteria", ...) if unknown."""
    try:
        return CRITERIA_SETS[set_name]
    except KeyError:
        raise ParameterError("criteria", set_name, "one of " + ", ".join(CRITERIA_SETS)) from None


def area_under(angles_rad, gz_m, lo_rad: float, hi_rad: float) -> float:
    """Integral of GZ (m rad) from lo to hi of the piecewise-linear curve (exact limits)."""
    a = np.asarray(angles_rad, dtype=float)
    g = np.asarray(gz_m, dtype=float)
    if lo_rad < a[0] - 1e-12 or hi_rad > a[-1] + 1e-12:
        raise ParameterError("angles_deg", [math.degrees(a[0]), math.degrees(a[-1])],
                             f"a curve covering {math.degrees(lo_rad):g}.."
                             f"{math.degrees(hi_rad):g} deg")
    inside = (a > lo_rad) & (a < hi_rad)
    x = np.concatenate([[lo_rad], a[inside], [hi_rad]])
    y = np.interp(x, a, g)
    return float(np.trapezoid(y, x))


def _values(angles_rad, gz_m, gm0_m, crits) -> list[float]:
    a = np.asarray(angles_rad, dtype=float)
    g = np.asarray(gz_m, dtype=float)
    if a.shape != g.shape or a.ndim != 1 or len(a) < 2:
        raise ParameterError("gz_m", len(g), f"{len(a)} values, one per heel")
    out = []
    for c in crits:
        if c.kind == "area":
            out.append(area_under(a, g, math.radians(c.lo_deg), math.radians(c.hi_deg)))
        elif c.kind == "gz_from":
            sel = a >= math.radians(c.lo_deg) - 1e-12
            if not sel.any():
                raise ParameterError("angles_deg", math.degrees(a[-1]),
                                     f"a curve reaching {c.lo_deg:g} deg")
            out.append(float(g[sel].max()))
        elif c.kind == "angle_of_max":
            out.append(float(math.degrees(a[int(np.argmax(g))])))
        else:
            out.append(float(gm0_m))
    return out


def criterion_values(angles_rad, gz_m, gm0_m: float, set_name: str) -> dict[str, float]:
    """Name -> value of every criterion of the set on the curve (no added lever)."""
    crits = criteria_set(set_name)
    return dict(zip([c.name for c in crits], _values(angles_rad, gz_m, gm0_m, crits),
                    strict=True))


def evaluate_criteria(angles_rad, gz_m, gm0_m: float, set_name: str,
                      gz_added_m: float = 0.0) -> CriteriaReport:
    """Evaluate ``set_name`` on GZ + gz_added_m (m) at heels ``angles_rad``; GM0 (m) unchanged."""
    crits = criteria_set(set_name)
    g = np.asarray(gz_m, dtype=float) + float(gz_added_m)
    vals = _values(angles_rad, g, gm0_m, crits)
    res = tuple(CriterionResult(c.name, v, c.required, c.unit, v - c.required,
                                bool(v >= c.required - 1e-12))
                for c, v in zip(crits, vals, strict=True))
    return CriteriaReport(set_name, float(gz_added_m), res, all(r.passed for r in res))


def required_lever_from_values(values: dict[str, float], set_name: str) -> float | None:
    """Least constant GZ_added (m) for criterion values (as :func:`criterion_values`); exact.

    Each area or GZ criterion needs GZ_added >= (required - value) / coefficient; the heel of
    maximum GZ and GM0 do not move with a constant lever, so if either fails no lever helps
    (None).
    """
    need = 0.0
    for c in criteria_set(set_name):
        v = float(values[c.name])
        k = c.lever_coefficient()
        if k == 0.0:
            if v < c.required - 1e-12:
                return None
        else:
            need = max(need, (c.required - v) / k)
    return need


def binding_criterion(values: dict[str, float], set_name: str) -> str | None:
    """Name of the criterion that sets the required lever (None if it already passes)."""
    best, name = 0.0, None
    for c in criteria_set(set_name):
        k = c.lever_coefficient()
        if k:
            need = (c.required - float(values[c.name])) / k
            if need > best:
                best, name = need, c.name
    return name


def required_added_lever(angles_rad, gz_m, gm0_m: float, set_name: str) -> float | None:
    """Least constant lever GZ_added (m) with which the curve passes ``set_name``; 0.0 if it
    passes already; None if no constant lever can (see :func:`lever_infeasibility_reason`)."""
    return required_lever_from_values(criterion_values(angles_rad, gz_m, gm0_m, set_name), set_name)


def lever_infeasibility_reason(angles_rad, gz_m, gm0_m: float, set_name: str) -> str | None:
    """Why no constant added lever passes the set, or None if one does."""
    vals = criterion_values(angles_rad, gz_m, gm0_m, set_name)
    for c in criteria_set(set_name):
        if c.lever_coefficient() == 0.0 and vals[c.name] < c.required - 1e-12:
            return (f"{c.name} = {vals[c.name]:.4g} {c.unit} < {c.required:g} {c.unit}: a constant "
                    "added lever moves neither the heel of maximum GZ nor GM0")
    return None

"""The share of time a craft is operable: sea states, their probabilities and the criteria that
hold in each (docs/operability.md#operability).

In each sea state ``i`` of a climate (:class:`gyrostab.models.sea.climate.SeaStates`) every
criterion ``c`` (:mod:`gyrostab.models.operability.criteria`) holds when its quantity is at most
its limit, ``x_c,i <= limit_c``; a missing value (NaN: the run failed) does not hold. The
operability of a criterion is the probability of the states in which it holds, and the
operability of the craft that of the states in which all hold,

    O_c = P_calm + sum_i p_i [x_c,i <= limit_c],
    O   = P_calm + sum_i p_i prod_c [x_c,i <= limit_c]

(the calm share holds every criterion), in percent (e.g. J. M. J. Journee and W. W. Massie,
*Offshore Hydromechanics*, TU Delft 2001, ch. 6; the NORDFORSK 1987 procedure). A route of legs
each spending a share ``w_l`` of the crossing gives ``O = sum_l w_l O_l``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gyrostab.models.errors import ParameterError


@dataclass(frozen=True, eq=False)
class OperabilityResult:
    """The operability (percent of time) of one condition (a leg, a heading) over its sea states.

    ``operability_pct`` all criteria, ``by_criterion_pct`` each alone, ``only_failing_pct`` the
    share of time each criterion is the only one failing (what relaxing it alone would win);
    ``holds`` (N,) whether all hold in each sea state, ``holds_by_criterion`` per criterion;
    ``probability`` (N,) and ``calm_probability`` as the climate gave them."""

    operability_pct: float
    by_criterion_pct: dict
    only_failing_pct: dict
    holds: np.ndarray
    holds_by_criterion: dict
    probability: np.ndarray
    calm_probability: float
    criteria: tuple = field(default_factory=tuple)

    def to_dict(self) -> dict:
        """Plain dict for --json: the percentages, the criteria and the per-state verdicts."""
        return {"operability_pct": self.operability_pct,
                "by_criterion_pct": dict(self.by_criterion_pct),
                "only_failing_pct": dict(self.only_failing_pct),
                "calm_probability": self.calm_probability,
                "criteria": [c.to_dict() for c in self.criteria],
                "sea_states": {"probability": self.probability, "holds": self.holds,
                               "holds_by_criterion": dict(self.holds_by_criterion)}}


def _percent(share: float) -> float:
    """A share of time in percent, within [0, 100]: a sum of probabilities that add up to 1
    may pass it by a rounding error (100.00000000000001)."""
    return _clip(100.0 * share)


def _clip(pct: float) -> float:
    return min(100.0, max(0.0, pct))


def operability(values: dict, criteria, probability, calm_probability: float = 0.0
                ) -> OperabilityResult:
    """The operability of sea states of ``probability`` (N,) (with the calm share
    ``calm_probability``; together they sum to 1) for ``criteria`` (a sequence of
    :class:`~gyrostab.models.operability.criteria.Criterion`), given ``values``: the criterion's
    quantity -> its value in each sea state (N,) (module docstring)."""
    p = np.asarray(probability, float)
    calm = float(calm_probability)
    if p.ndim != 1 or np.any(~np.isfinite(p)) or np.any(p < 0) or not 0 <= calm <= 1 \
            or abs(p.sum() + calm - 1) > 1e-9:
        raise ParameterError("probability", p.sum() + calm if p.ndim == 1 else p.shape,
                             "sea-state probabilities >= 0 that, with the calm share, sum to 1")
    criteria = tuple(criteria)
    if not criteria:
        raise ParameterError("criteria", criteria, "at least one criterion")
    holds_by = {}
    for c in criteria:
        if c.quantity not in values:
            raise ParameterError("values", sorted(values), f"a value of {c.quantity!r} per "
                                 f"sea state for criterion {c.name!r}")
        x = np.asarray(values[c.quantity], float)
        if x.shape != p.shape:
            raise ParameterError(f"values[{c.quantity!r}]", x.shape, f"one value per sea state "
                                 f"({p.size})")
        holds_by[c.name] = np.where(np.isnan(x), False, x <= c.limit)
    stack = np.array(list(holds_by.values()))
    holds = stack.all(axis=0)
    pct = _percent(calm + float(p[holds].sum()))
    by = {name: _percent(calm + float(p[h].sum())) for name, h in holds_by.items()}
    only = {}
    for k, name in enumerate(holds_by):
        others = np.delete(stack, k, axis=0).all(axis=0) if len(stack) > 1 else np.ones_like(holds)
        only[name] = _percent(float(p[others & ~stack[k]].sum()))
    return OperabilityResult(pct, by, only, holds, holds_by, p, calm, criteria)


def climate_operability(states, values: dict, criteria) -> OperabilityResult:
    """:func:`operability` over the sea states of a climate (a
    :class:`gyrostab.models.sea.climate.SeaStates`: its probabilities and calm share)."""
    return operability(values, criteria, states.probability, states.calm_probability)


def route_operability(results: dict, shares: dict) -> dict:
    """The operability of a route: ``results`` leg -> :class:`OperabilityResult`, ``shares`` leg
    -> its share of the crossing's time (summing to 1). Returns ``{"operability_pct",
    "by_criterion_pct", "by_leg": {leg: pct}}`` with ``O = sum_l w_l O_l``."""
    if set(results) != set(shares):
        raise ParameterError("shares", sorted(shares), f"one share per leg: {sorted(results)}")
    w = {k: float(v) for k, v in shares.items()}
    if any(not (v >= 0) for v in w.values()) or abs(sum(w.values()) - 1) > 1e-9:
        raise ParameterError("shares", w, "shares of time >= 0 summing to 1")
    names = set.intersection(*(set(r.by_criterion_pct) for r in results.values()))
    return {"operability_pct": _clip(sum(w[k] * r.operability_pct for k, r in results.items())),
            "by_criterion_pct": {n: _clip(sum(w[k] * r.by_criterion_pct[n]
                                              for k, r in results.items()))
                                 for n in sorted(names)},
            "by_leg": {k: r.operability_pct for k, r in results.items()}}

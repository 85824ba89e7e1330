"""Flywheel design: static sizing against the GZ criteria, weight and power, its mass-power
front, and the dynamic co-design with its verified outer loop. Names are imported on first use.
"""
from __future__ import annotations

from gyrostab._lazy import lazy_exports as _lazy_exports

_EXPORTS = {
    "SizingOptions": "gyrostab.sizing.options",
    "DynamicOptions": "gyrostab.sizing.options",
    "options_from_items": "gyrostab.sizing.options",
    "StaticSizingResult": "gyrostab.sizing.static",
    "solve_static": "gyrostab.sizing.static",
    "max_momentum_design": "gyrostab.sizing.static",
    "ParetoFront": "gyrostab.sizing.pareto",
    "pareto_front": "gyrostab.sizing.pareto",
    "DynamicSizingResult": "gyrostab.sizing.dynamic",
    "solve_dynamic": "gyrostab.sizing.dynamic",
    "verify_in_simulator": "gyrostab.sizing.dynamic",
    "VerifiedCodesign": "gyrostab.sizing.verified",
    "solve_verified": "gyrostab.sizing.verified",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)

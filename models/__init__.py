"""The physics: scenarios, the roll-precession dynamics, the simulator, hulls, hydrostatics and
the stability criteria. Names are imported on first use (``gyrostab.models.simulate``).
"""
from __future__ import annotations

from gyrostab._lazy import lazy_exports as _lazy_exports

_EXPORTS = {
    "GyrostabError": "gyrostab.models.errors",
    "ParameterError": "gyrostab.models.errors",
    "Scenario": "gyrostab.models.params",
    "load_scenario": "gyrostab.models.scenario",
    "preset_names": "gyrostab.models.scenario",
    "replace": "gyrostab.models.scenario",
    "with_overrides": "gyrostab.models.scenario",
    "apply_overrides": "gyrostab.models.scenario",
    "scenario_from_dict": "gyrostab.models.scenario",
    "scenario_to_toml": "gyrostab.models.scenario",
    "Simulator": "gyrostab.models.simulator",
    "SimulationResult": "gyrostab.models.simulator",
    "simulate": "gyrostab.models.simulator",
    "Hull": "gyrostab.models.hull",
    "GZTable": "gyrostab.models.hull",
    "box_hull": "gyrostab.models.hull",
    "load_hull": "gyrostab.models.hull",
    "load_hull_or_table": "gyrostab.models.hull",
    "GZCurve": "gyrostab.models.hydrostatics",
    "UprightHydrostatics": "gyrostab.models.hydrostatics",
    "gz_curve": "gyrostab.models.hydrostatics",
    "upright_hydrostatics": "gyrostab.models.hydrostatics",
    "CRITERIA_SETS": "gyrostab.models.criteria",
    "criteria_set": "gyrostab.models.criteria",
    "evaluate_criteria": "gyrostab.models.criteria",
    "required_added_lever": "gyrostab.models.criteria",
    "CriteriaVerdict": "gyrostab.models.stability",
    "StabilityAnalysis": "gyrostab.models.stability",
    "analyse_loading": "gyrostab.models.stability",
    "analyse_scenario": "gyrostab.models.stability",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)

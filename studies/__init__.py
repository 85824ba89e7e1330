"""Studies on top of the physics: the runners (simulate, gz, size, codesign, decay, rao; compare is
:func:`gyrostab.compare`, the submodule :mod:`gyrostab.studies.compare` keeps its name), parameter
sweeps and their executors, the mass-endurance front and the main study. Names are imported on
first use.
"""
from __future__ import annotations

from gyrostab._lazy import lazy_exports as _lazy_exports

_EXPORTS = {
    "simulate": "gyrostab.studies.runners",
    "gz": "gyrostab.studies.runners",
    "size": "gyrostab.studies.runners",
    "codesign": "gyrostab.studies.runners",
    "decay": "gyrostab.studies.runners",
    "DecayResult": "gyrostab.studies.roll_decay",
    "rao": "gyrostab.studies.runners",
    "RaoResult": "gyrostab.studies.response_operators",
    "ComparisonResult": "gyrostab.studies.compare",
    "EnduranceFront": "gyrostab.studies.endurance",
    "endurance_metrics": "gyrostab.studies.endurance",
    "mass_endurance_front": "gyrostab.studies.endurance_study",
    "StudyDefinition": "gyrostab.studies.sweep",
    "ResultTable": "gyrostab.studies.sweep",
    "make_definition": "gyrostab.studies.sweep",
    "LocalExecutor": "gyrostab.studies.executors",
    "DaskExecutor": "gyrostab.studies.executors",
    "SerialExecutor": "gyrostab.studies.executors",
    "make_executor": "gyrostab.studies.executors",
    "open_study_dir": "gyrostab.studies.executors",
    "StudyConfig": "gyrostab.studies.study_parts",
    "QUICK": "gyrostab.studies.study_parts",
    "run_study": "gyrostab.studies.study",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)

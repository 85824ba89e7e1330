"""gyrostab: active gyroscopic roll stabilisation of small, slender craft.

The package faces are ``gyrostab.models`` (physics), ``gyrostab.mpc`` (controllers),
``gyrostab.sizing`` (flywheel design) and ``gyrostab.studies`` (studies, command line). The
common entry points are exported here and imported on first use (``import gyrostab`` stays
light): ``load_scenario``, ``simulate``, ``compare``, ``gz``, ``size``, ``codesign``, ``decay``,
``rao``, ``run_study``; see docs/api.md.
"""
from __future__ import annotations

from importlib import metadata as _metadata

from gyrostab._lazy import lazy_exports as _lazy_exports

try:
    __version__ = _metadata.version("gyrostab")
except _metadata.PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

_EXPORTS = {
    "models": "", "mpc": "", "sizing": "", "studies": "",
    "load_scenario": "gyrostab.models.scenario", "preset_names": "gyrostab.models.scenario",
    "replace": "gyrostab.models.scenario", "with_overrides": "gyrostab.models.scenario",
    "Scenario": "gyrostab.models.params",
    "GyrostabError": "gyrostab.models.errors", "ParameterError": "gyrostab.models.errors",
    "simulate": "gyrostab.studies.runners", "compare": "gyrostab.studies.runners",
    "gz": "gyrostab.studies.runners", "size": "gyrostab.studies.runners",
    "codesign": "gyrostab.studies.runners", "decay": "gyrostab.studies.runners",
    "rao": "gyrostab.studies.runners",
    "run_study": "gyrostab.studies.study", "StudyConfig": "gyrostab.studies.study_parts",
    "QUICK": "gyrostab.studies.study_parts",
}
__all__ = ["__version__", *_EXPORTS]
__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)

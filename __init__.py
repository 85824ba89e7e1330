"""gyrostab: active gyroscopic roll stabilisation of small, slender craft.

The package faces are ``gyrostab.models`` (physics), ``gyrostab.mpc`` (controllers),
``gyrostab.sizing`` (flywheel design) and ``gyrostab.studies`` (studies, command line).
"""
from __future__ import annotations

from importlib import metadata as _metadata

try:
    __version__ = _metadata.version("gyrostab")
except _metadata.PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

__all__ = ["__version__"]

"""Lazy exports of a package face: names resolved on first use (PEP 562 module ``__getattr__``),
so importing a package stays light."""
from __future__ import annotations

import importlib


def lazy_exports(package: str, exports: dict[str, str]):
    """``(__getattr__, __dir__)`` for ``package`` exporting ``name -> module`` (a module path,
    or ``""`` for the subpackage of that name)."""

    def __getattr__(name: str):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module = exports[name]
        value = importlib.import_module(f"{package}.{name}" if not module else module)
        if module:
            value = getattr(value, name)
        globals_of = importlib.import_module(package).__dict__
        globals_of[name] = value  # resolved once
        return value

    def __dir__():
        return sorted(set(importlib.import_module(package).__dict__) | set(exports))

    return __getattr__, __dir__

"""Shared fixtures: scenarios from the presets with overrides; an empty compile cache."""
import os
import shutil

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def preset():
    """``preset(name, *overrides)`` -> validated Scenario."""
    from gyrostab.models.scenario import load_scenario

    def make(name, *overrides):
        return load_scenario(name, list(overrides))

    return make


@pytest.fixture
def empty_compile_cache(tmp_path, monkeypatch):
    """An empty compile-cache folder of this test (``$GYROSTAB_CACHE``), compiling on, nothing
    loaded or swept in this process yet; skips where no C compiler is found."""
    from gyrostab.models import compile_cache as cc

    if shutil.which(os.environ.get("CC", "gcc")) is None:
        pytest.skip("no C compiler")
    monkeypatch.setenv("GYROSTAB_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("GYROSTAB_JIT", "1")
    monkeypatch.setattr(cc, "_LOADED", {})
    monkeypatch.setattr(cc, "_SWEPT", set())
    return tmp_path / "cache"

"""Shared fixtures: scenarios from the presets with overrides."""
import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def preset():
    """``preset(name, *overrides)`` -> validated Scenario."""
    from gyrostab.models.scenario import load_scenario

    def make(name, *overrides):
        return load_scenario(name, list(overrides))

    return make

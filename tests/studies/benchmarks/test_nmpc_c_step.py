"""The bench's C step: the exported NMPC of the bench case, driven over a closed loop and
replayed through the timing program, gives the closed loop's torques exactly."""
import functools

import pytest

from gyrostab.models.config.scenario import load_scenario
from gyrostab.mpc.export import build
from gyrostab.studies.benchmarks import nmpc
from gyrostab.studies.benchmarks.nmpc import CASE, c_step

#: Quicker to compile than the bench's -O2 (tests/mpc/export/test_export.py compiles with the
#: same): the library and the timing program are built alike, without contraction, so the
#: replay gives the closed loop's torques exactly at either level.
FAST = ("-O1", "-ffp-contract=off")


@pytest.mark.slow
def test_c_step_replays_the_closed_loop_torques_exactly(monkeypatch):
    monkeypatch.setattr(nmpc, "compile_library", functools.partial(
        build.compile_library, flags=(*FAST, "-fPIC", "-shared")))
    monkeypatch.setattr(nmpc, "time_steps", functools.partial(build.time_steps, flags=FAST))
    r = c_step(load_scenario(CASE), 1)
    assert r["max_torque_diff"] == 0.0
    assert 0.0 < r["step_us_median"] <= r["step_us_p99"]

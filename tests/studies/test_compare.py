"""The comparison study and `gyrostab compare`."""
from __future__ import annotations

import json

import pytest

from gyrostab.models.errors import ParameterError
from gyrostab.models.scenario import load_scenario
from gyrostab.studies.compare import compare, parse_controllers

KEYS = ("time_over_precession_limit_s", "motor_energy_J", "roll_reduction_pct",
        "solve_ms_median", "solve_ms_p99", "solver_failures", "rms_roll_deg",
        "max_abs_precession_deg", "closed_loop_cost")


def test_compare_reports_every_metric_and_the_locked_reference():
    sc = load_scenario("thesis-disturbed-periodic-wave")
    res = compare(sc, ["pole", "lqr", "nmpc", "locked"], 12.0)
    d = res.to_dict()
    assert set(d["controllers"]) == {"pole", "lqr", "nmpc", "locked"}
    for m in d["controllers"].values():
        for k in KEYS:
            assert k in m
    c = d["controllers"]
    assert c["locked"]["roll_reduction_pct"] == pytest.approx(0.0)
    assert c["nmpc"]["roll_reduction_pct"] > 50.0
    assert c["nmpc"]["solve_ms_median"] > 0 and c["nmpc"]["solver_failures"] == 0
    assert c["pole"]["solve_ms_median"] is None
    # the thesis's gains pass 70 deg and are lost at ~8.7 s; the NMPC stays inside
    assert c["pole"]["time_over_precession_limit_s"] > 0.0 and not c["pole"]["held"]
    assert c["nmpc"]["time_over_precession_limit_s"] == 0.0 and c["nmpc"]["held"]


def test_compare_command_json_and_plot(tmp_path, capsys):
    from gyrostab.studies.cli import main

    png = tmp_path / "cmp.png"
    rc = main(["compare", "--scenario", "thesis-water-a", "--controllers", "pole,locked",
               "--duration", "1", "--json", "--plot", str(png)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["scenario"] == "thesis-water-a"
    assert set(out["controllers"]) == {"pole", "locked"}
    assert png.stat().st_size > 10_000
    rc = main(["compare", "--scenario", "thesis-water-a", "--controllers", "pole",
               "--duration", "0.5"])
    assert rc == 0
    assert "roll_reduction_pct" in capsys.readouterr().out


def test_unknown_controller_name_is_rejected():
    sc = load_scenario("thesis-water-a")
    with pytest.raises(ParameterError) as err:
        parse_controllers("pole,mpc", sc)
    assert err.value.key == "--controllers"
    # the default set compares the scenario's NMPC with its other disturbance knowledge
    assert "nmpc-preview" in parse_controllers(None, sc)       # estimated by default
    preview = load_scenario("thesis-water-a", ['controller.disturbance="preview"'])
    assert "nmpc-estimated" in parse_controllers(None, preview)

"""The comparison study and `gyrostab compare`."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from gyrostab.models.config.scenario import load_scenario
from gyrostab.models.errors import ParameterError
from gyrostab.studies.analyses.compare import compare, parse_controllers

KEYS = ("time_over_precession_limit_s", "motor_energy_J", "roll_reduction_pct",
        "solve_ms_median", "solve_ms_p99", "solver_failures", "rms_roll_deg",
        "max_abs_precession_deg", "roll_std_deg", "mean_roll_deg", "max_abs_roll_deg",
        "significant_roll_amplitude_deg", "precession_std_deg", "mean_precession_deg",
        "significant_precession_amplitude_deg", "window_s", "first_limit_s",
        "time_over_limit_s", "lost_at_s")


def test_compare_reports_every_metric_and_the_locked_reference():
    sc = load_scenario("thesis-disturbed-periodic-wave")
    res = compare(sc, ["pole", "lqr", "nmpc", "locked"], 12.0)
    d = res.to_dict()
    assert set(d["controllers"]) == {"pole", "lqr", "nmpc", "locked"}
    assert d["window_s"] == [0.0, 12.0]
    for m in d["controllers"].values():
        for k in KEYS:
            assert k in m
        assert "closed_loop_cost" not in m
    c = d["controllers"]
    assert c["locked"]["roll_reduction_pct"] == pytest.approx(0.0)
    assert c["nmpc"]["roll_reduction_pct"] > 50.0
    assert c["nmpc"]["solve_ms_median"] > 0 and c["nmpc"]["solver_failures"] == 0
    assert c["pole"]["solve_ms_median"] is None
    # the thesis's gains pass 70 deg and are lost at ~8.7 s; the NMPC stays inside
    assert c["pole"]["time_over_precession_limit_s"] > 0.0 and not c["pole"]["held"]
    # ... so it gets no roll reduction (it showed 96.7 %), and its peaks stop before the loss
    assert c["pole"]["lost_at_s"] == pytest.approx(8.7, abs=0.2)
    assert c["pole"]["roll_reduction_pct"] is None
    assert c["pole"]["max_abs_precession_deg"] < 90.0
    assert c["pole"]["window_s"][1] < c["pole"]["lost_at_s"]
    assert c["nmpc"]["lost_at_s"] is None and c["nmpc"]["window_s"] == [0.0, 12.0]
    assert c["nmpc"]["time_over_precession_limit_s"] == 0.0 and c["nmpc"]["held"]


def test_lost_gyro_gets_no_roll_reduction_and_locked_runs_the_full_window(preset):
    """Issue 13, item 2: positive feedback on the precession loses the gyro at ~0.2 s; the
    locked reference starts past the 10 deg roll limit and still runs the whole 2 s."""
    from gyrostab.studies.cli.compare import csv_rows

    sc = preset("thesis-water-a", "controller.gains=[-200, -20, 0, 0]", "controller.poles=none",
                "simulation.duration=2", "simulation.roll_limit_deg=10")
    res = compare(sc, ["pole", "locked"])
    d = res.to_dict()
    assert d["window_s"] == [0.0, 2.0]
    lost, ref = d["controllers"]["pole"], d["controllers"]["locked"]
    assert lost["stop_reason"] == "precession_limit"
    assert lost["lost_at_s"] == pytest.approx(0.205, abs=0.01)
    assert lost["roll_reduction_pct"] is None and not lost["held"]
    # the peaks are those of the last instant before the loss, not of the sample past it
    assert lost["window_s"] == pytest.approx([0.0, 0.2])
    assert lost["max_abs_precession_deg"] < 90.0
    run = res.runs["pole"]
    last = int(round(lost["window_s"][1] / run.dt))
    assert lost["max_abs_gyro_torque_Nm"] == pytest.approx(
        float(abs(run.gyro_torque[:last + 1]).max()), rel=1e-12)
    assert lost["max_abs_gyro_torque_Nm"] < abs(run.gyro_torque[-1])
    # the locked run does not stop at its roll limit: it is measured over the full window
    assert ref["stop_reason"] == "duration" and ref["lost_at_s"] is None
    assert ref["window_s"] == [0.0, 2.0] and res.runs["locked"].t[-1] == pytest.approx(2.0)
    assert ref["first_limit_s"] == 0.0 and ref["time_over_limit_s"] > 0.5
    assert ref["endurance_s"] == 0.0 and not ref["held"]
    assert ref["roll_reduction_pct"] == pytest.approx(0.0, abs=1e-12)
    # tables say "lost", never a number
    rows = {r["controller"]: r for r in res.table_rows()}
    assert rows["pole"]["roll_reduction_pct"] == "lost"
    assert rows["locked"]["roll_reduction_pct"] == pytest.approx(0.0, abs=1e-12)
    csv, _ = csv_rows(res)
    assert csv[0]["roll_reduction_pct"] == "lost"


def test_metrics_window_starts_at_metrics_start(preset):
    sc = preset("thesis-water-a", "simulation.duration=1", "simulation.metrics_start_s=0.5")
    d = compare(sc, ["locked"]).to_dict()
    m = d["controllers"]["locked"]
    assert d["window_s"] == [0.5, 1.0] and m["window_s"] == pytest.approx([0.5, 1.0])
    assert m["roll_reduction_pct"] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ParameterError) as err:
        compare(sc, ["locked"], 0.5)
    assert err.value.key == "simulation.metrics_start_s"
    with pytest.raises(ParameterError) as err:
        preset("thesis-water-a", "simulation.metrics_start_s=10")
    assert err.value.key == "simulation.metrics_start_s"


def test_compare_command_json_and_plot(tmp_path, capsys):
    from gyrostab.studies.cli.main import main

    png = tmp_path / "cmp.png"
    rc = main(["compare", "--untuned", "--scenario", "thesis-water-a", "--controllers",
               "pole,locked", "--duration", "1", "--json", "--plot", str(png)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["scenario"] == "thesis-water-a"
    assert set(out["controllers"]) == {"pole", "locked"}
    assert png.stat().st_size > 10_000
    rc = main(["compare", "--untuned", "--scenario", "thesis-water-a", "--controllers", "pole",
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


def test_realisations_are_pooled_with_their_spread_and_the_spectral_statistic(preset):
    """Two sea seeds on a short fixed record: the figures are the seeds' means (peaks the
    largest), each seed's roll std is listed with their range and a 95 % interval, and the
    linear controllers carry the spectral roll std beside."""
    from gyrostab.models.sea.record import Z95
    from gyrostab.studies.analyses.compare import realisation_crafts

    sc = preset("newt-stockholm", "simulation.duration=20")
    res = compare(sc, ["lqr", "brake", "locked"], realisations=2)
    d = res.to_dict()
    assert d["seeds"] == [1, 2] and d["record"] is None and d["window_s"] == [0.0, 20.0]
    for name in ("lqr", "brake", "locked"):
        m = d["controllers"][name]
        seeds = [r["roll_std_deg"] for r in m["realisations"]]
        assert [r["seed"] for r in m["realisations"]] == [1, 2]
        assert m["roll_std_deg"] == pytest.approx(np.mean(seeds), rel=1e-12)
        assert m["roll_std_range_deg"] == [min(seeds), max(seeds)]
        eps = m["roll_std_rel_error"]
        assert eps > 0 and m["roll_std_ci95_deg"] == pytest.approx(
            [m["roll_std_deg"] * (1 - Z95 * eps), m["roll_std_deg"] * (1 + Z95 * eps)])
    c = d["controllers"]
    assert c["lqr"]["rao_roll_std_deg"] == pytest.approx(0.0973, rel=0.01)
    assert c["locked"]["rao_roll_std_deg"] == pytest.approx(8.51, rel=0.01)
    assert "rao_roll_std_deg" not in c["brake"]          # not a linear law
    assert [c.wave.seed for c in realisation_crafts(gyrostab_craft(sc), 3)] == [1, 2, 3]
    rows = {r["controller"]: r for r in res.table_rows()}
    assert rows["lqr"]["roll_std_ci95_deg"].count("..") == 1 and "realisations" not in rows["lqr"]


def gyrostab_craft(sc):
    from gyrostab.models.craft import Craft
    return Craft.from_scenario(sc)


#: The tests that read ``stockholm`` run on one worker (``--dist loadgroup``, pyproject.toml),
#: so its records are run once, not on each worker.
STOCKHOLM = pytest.mark.xdist_group("stockholm-records")


@pytest.fixture(scope="module")
def stockholm():
    """newt-stockholm with its default settings: two stationary records of 754 s (a 27 s
    burn-in and 727 s measured), locked and LQR (about 15 CPU s)."""
    return compare(load_scenario("newt-stockholm"), ["locked", "lqr"]).to_dict()


@pytest.mark.slow
@STOCKHOLM
def test_stationary_locked_and_lqr_agree_with_the_spectrum(stockholm):
    rec = stockholm["record"]
    assert stockholm["seeds"] == [1, 2]
    assert stockholm["window_s"] == pytest.approx([27.08, 753.82])
    assert rec["components"] == 200 and rec["realisations"] == 2
    c = stockholm["controllers"]
    # locked 8.55 deg against rao's 8.51 (+0.4 %), LQR 0.0984 against 0.0973 (+1.2 %)
    assert abs(c["locked"]["rao_difference_pct"]) < 10.0
    assert abs(c["lqr"]["rao_difference_pct"]) < 10.0
    assert c["locked"]["roll_std_deg"] == pytest.approx(8.55, rel=0.01)
    assert c["lqr"]["roll_std_deg"] == pytest.approx(0.0984, rel=0.01)
    assert c["lqr"]["roll_reduction_pct"] == pytest.approx(98.85, abs=0.05)
    assert c["locked"]["lost_at_s"] is None and c["lqr"]["lost_at_s"] is None


@pytest.mark.slow
@STOCKHOLM
def test_two_seeds_agree_within_the_stated_interval(stockholm):
    from gyrostab.models.sea.record import Z95

    for name in ("locked", "lqr"):
        m = stockholm["controllers"][name]
        s1, s2 = (r["roll_std_deg"] for r in m["realisations"])
        per_seed = m["roll_std_rel_error"] * math.sqrt(2)       # one record's
        # the difference of two records has sqrt(2) times one's standard error
        assert abs(s1 - s2) <= Z95 * math.sqrt(2) * per_seed * m["roll_std_deg"]
        lo, hi = m["roll_std_ci95_deg"]
        assert lo < m["roll_std_deg"] < hi and lo < s1 < hi and lo < s2 < hi


def test_a_run_lost_before_its_window_has_no_figures_and_no_error():
    # a 2.35 kg flywheel under the thesis's pole placement is lost within 0.2 s of the start,
    # before the 3 s burn-in ends: no precession peak in the window, and no roll reduction
    from gyrostab.models.config.scenario import load_scenario, replace
    from gyrostab.studies.analyses.compare import compare

    sc = replace(load_scenario("newt-stockholm"),
                 gyro={"mass": 2.35, "radius": 0.0984, "thickness": 0.00984, "spin": 910.6},
                 wave={"kind": "irregular", "height": 0.2, "period": 2.0},
                 simulation={"record": "fixed", "duration": 6.0, "metrics_start_s": 3.0})
    m = compare(sc, ("pole",), tuned=False, spectral=False).controllers["pole"]
    assert m["lost_at_s"] is not None and m["lost_at_s"] < 3.0
    assert m["max_abs_precession_deg"] is None and m["max_precession_violation_deg"] is None
    assert m["roll_reduction_pct"] is None and m["held"] is False

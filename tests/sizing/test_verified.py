"""The co-design's verified outer loop: a design whose simulated check misses its targets is
refined or reported failed with the missed targets, never passed."""
import json
from types import SimpleNamespace

import pytest

from gyrostab.models.config.scenario import load_scenario, replace
from gyrostab.models.errors import ParameterError
from gyrostab.sizing import verified
from gyrostab.sizing.options import DynamicOptions
from gyrostab.studies.cli.main import main

#: One worker runs this module with the study tests (``--dist loadgroup``): the co-design
#: solves and their simulated checks are shared through ``shared_codesign`` (tests/conftest.py):
#: without a refinement (the API and ``size --verify``) the loop's first iteration is the refined
#: loop's first iteration, the same deterministic solve and simulation, and the study of
#: newt-stockholm solves the same regular design wave. What the tests check, the outer loop's
#: verdicts on those results, is unchanged.
pytestmark = pytest.mark.xdist_group("quick-study")


@pytest.fixture(scope="module")
def stockholm_wave():
    return replace(load_scenario("newt-stockholm"), wave={"kind": "regular"})


@pytest.fixture(autouse=True)
def same_solve_once(shared_codesign):
    """Every test here shares the process's co-design solves."""
    return shared_codesign


def test_missed_targets_against_the_stated_limits():
    dyn = DynamicOptions()   # 3 deg roll amplitude, 70 deg precession
    check = {"roll_amplitude_deg": 3.05, "max_abs_precession_deg": 100.0,
             "stop_reason": "precession_limit", "stopped_at_s": 2.5}
    missed = verified.missed_targets(check, dyn, periods=5, period_s=1.6)
    # 3.05 is within the 2 % margin of 3; the precession and the lost run are missed
    assert [m["name"] for m in missed] == ["precession_limit", "held (precession_limit)"]
    assert missed[0]["value"] == 100.0 and missed[0]["limit"] == 70.0
    assert missed[1]["value"] == 2.5 and missed[1]["limit"] == pytest.approx(8.0)
    # tightened by the missed ratio, at least halved since the run was lost
    nxt = verified._tightened(dyn, missed, lost=True)
    assert nxt.precession_bound_deg == pytest.approx(35.0)
    assert nxt.roll_target_deg == 3.0
    ok = dict(check, max_abs_precession_deg=69.0, stop_reason="duration", stopped_at_s=8.0)
    assert verified.missed_targets(ok, dyn, 5, 1.6) == []


def test_an_impossible_target_is_reported_failed(monkeypatch, stockholm_wave):
    # stand-ins for the solve and the simulation: every check misses the roll target by 20x
    calls = []

    def fake_solve(scenario, options, dyn):
        calls.append(dyn.roll_target_deg)
        return SimpleNamespace(status="optimal", reason=None, mass_kg=1.0, period_s=1.6,
                               dynamic_options=dyn.to_dict(), to_dict=lambda: {})

    def fake_check(res, scenario, periods=5):
        return {"roll_amplitude_deg": 20 * res.dynamic_options["roll_target_deg"],
                "max_abs_precession_deg": 10.0, "stop_reason": "duration",
                "stopped_at_s": 8.0}

    monkeypatch.setattr(verified, "verify_in_simulator", fake_check)
    monkeypatch.setattr(verified, "solve_dynamic", fake_solve)
    out = verified.solve_verified(stockholm_wave, dynamic=DynamicOptions(roll_target_deg=0.5),
                                  refinements=3)
    d = json.loads(json.dumps(out.to_dict(), default=float))
    assert d["verified"] is False
    # 0.5 -> 0.025 deg is below the 0.05 deg floor: one solve, then failed
    assert calls == [0.5] and len(d["iterations"]) == 1
    assert d["missed"] == [{"name": "roll_amplitude", "value": 10.0, "limit": 0.5,
                            "unit": "deg"}]
    assert "below their floors" in d["reason"] and "roll_amplitude 10 against 0.5" in d["reason"]


def test_without_refinement_the_stockholm_design_fails_its_check(stockholm_wave):
    out = verified.solve_verified(stockholm_wave, refinements=0)
    assert out.result.status == "optimal" and out.verified is False
    names = [m["name"] for m in out.missed]
    assert "precession_limit" in names
    prec = next(m for m in out.missed if m["name"] == "precession_limit")
    assert prec["limit"] == 70.0 and prec["value"] > 70.0 * 1.02
    assert prec["value"] == pytest.approx(out.verification["max_abs_precession_deg"])
    assert out.iterations[0]["missed"] == names
    assert out.verification["within_targets"] is False


@pytest.mark.slow
def test_refined_until_the_check_passes(stockholm_wave):
    out = verified.solve_verified(stockholm_wave, refinements=3)
    assert out.verified is True and out.missed == []
    assert len(out.iterations) >= 2
    first, last = out.iterations[0], out.iterations[-1]
    assert first["missed"] and not last["missed"]
    assert last["precession_bound_deg"] < first["precession_bound_deg"]
    assert out.verification["max_abs_precession_deg"] <= 70.0 * 1.02
    assert out.verification["roll_amplitude_deg"] <= 3.0 * 1.02
    assert out.verification["stop_reason"] == "duration"
    assert out.verification["within_targets"] is True   # against the stated targets


def test_bad_refinements_rejected_before_solving(stockholm_wave):
    with pytest.raises(ParameterError, match="refinements"):
        verified.solve_verified(stockholm_wave, refinements=-1)
    with pytest.raises(ParameterError, match="periods"):
        verified.solve_verified(stockholm_wave, periods=0)


def test_size_verify_says_failed(capsys):
    rc = main(["size", "--mode", "dynamic", "--scenario", "newt-stockholm", "--set",
               'wave.kind="regular"', "--verify", "--refinements", "0", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert rc == 1 and data["verified"] is False
    assert any(m["name"] == "precession_limit" and m["limit"] == 70.0 for m in data["missed"])
    assert data["simulation"]["max_abs_precession_deg"] > 70.0

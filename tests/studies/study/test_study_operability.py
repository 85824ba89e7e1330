"""The study's operability answers: in study.json and the report with their figures, their
numbers consistent with one another and with the parts they come from (the quick study), and
the size rule and the time domain's bounds on constructed results."""
import json
import re

import pytest

from gyrostab.studies.study.answers import RECOMMENDATION
from gyrostab.studies.study.operability import (
    NEED_KEY,
    controller_key,
    mass_key,
    pct,
    pct_text,
    size_answer,
    summarise,
)
from gyrostab.studies.study.parts import QUICK, StudyConfig, config_from_dict
from gyrostab.studies.study.render import linked_files

#: ``quick_study`` (tests/conftest.py) is shared with test_study.py.
pytestmark = pytest.mark.xdist_group("quick-study")

TOL = 1e-9


def _section(report, sid):
    return next(s for s in report["sections"] if s["id"] == sid)


def test_the_answers_carry_their_operability_with_figures(quick_study):
    out, report = quick_study
    data = json.loads((out / "study.json").read_text())
    a = data["answers"]
    need, size, ctrl = (a["need"]["operability"], a["size"]["operability"],
                        a["controller"]["operability"])
    for x in (need, size, ctrl):
        assert x["status"] == "ok"
    files = set(linked_files(report))
    for figure in (need["figure"], size["figure"], ctrl["figure"]):
        assert figure in files and (out / figure).read_bytes()[:4] == b"\x89PNG"
    # the climate is named and labelled an estimate, the criteria with their sources
    assert need["climate"]["name"] == "stockholm" and need["climate"]["estimate"] is True
    assert {c["name"] for c in need["criteria"]} == {"rms_roll", "rms_lateral_acceleration",
                                                     "gyro_holding"}
    assert all(c["source"] for c in need["criteria"])
    assert size["target_pct"] == QUICK.operability_target_pct == 95.0
    # the summary's (a), (b), (c) each say it, with their figure; the section holds them all
    text = _section(report, "summary")["text"]
    for question, figure in (("(a) Does this hull need a gyro?", need["figure"]),
                             ("(b) Which unit?", size["figure"]),
                             ("(c) Which controller?", ctrl["figure"])):
        block = next(b for b in text.split("\n\n") if question in b)
        assert "**Operability:**" in block and figure in block
    assert "an estimate" in text
    md = (out / "report.md").read_text()
    assert '<a id="operability"></a>' in md
    sec = _section(report, "operability")
    assert not sec["error"]
    assert {f["file"] for f in sec["figures"]} == {need["figure"], size["figure"],
                                                   ctrl["figure"]}
    for f in sec["figures"]:
        assert f"({f['file']})" in md
    # no share of time prints past 100 %
    shares = [float(x) for x in re.findall(r"(\d+(?:\.\d+)?) %", text)]
    assert shares and max(shares) <= 100.0


def test_each_share_is_a_share_and_every_criterion_bounds_the_whole(quick_study):
    _, report = quick_study
    values = [v for k, v in report["results"].items() if k.startswith("operability")]
    summaries = []
    for v in values:
        summaries += list(v["controllers"].values()) if "controllers" in v else [v]
    assert len(summaries) >= 5
    for s in summaries:
        o = s["operability_pct"]
        assert 0.0 <= o <= 100.0
        # every criterion holds at least as often as all of them together
        for c, oc in s["by_criterion_pct"].items():
            assert 0.0 <= oc <= 100.0 and o <= oc + TOL, c
        # the share each criterion alone fails is at most what it fails in all
        for c, only in s["only_failing_pct"].items():
            assert only <= 100.0 - s["by_criterion_pct"][c] + TOL
        if s["bounds_pct"] is not None:
            lo, hi = s["bounds_pct"]
            assert lo - TOL <= o <= hi + TOL
            assert hi - lo == pytest.approx(s["time_domain"]["unrun_deciding_pct"], abs=1e-9)
            assert s["time_domain"]["run_points"] <= QUICK.operability_points


def test_the_controllers_at_the_unit_against_the_locked_gyro(quick_study):
    _, report = quick_study
    ctrl = report["answers"]["controller"]["operability"]
    locked = report["results"][controller_key("locked", ctrl["tuned_in"], ctrl["unit_tag"])]
    # a locked gimbal never reaches its stops
    assert locked["by_criterion_pct"]["gyro_holding"] == 100.0
    assert set(ctrl["controllers"]) == {"pole", "nmpc", "locked"}
    for name, x in ctrl["controllers"].items():
        assert x["status"] == "ok"
        v = report["results"][x["part"]]
        assert x["operability_pct"] == v["operability_pct"]
        # the route's share is the legs' shares of theirs
        legs = {leg["name"]: leg["share"] for leg in v["legs"]}
        assert x["operability_pct"] == pytest.approx(
            sum(legs[k] * o for k, o in x["by_leg_pct"].items()), abs=1e-9)
        # each stabilising law the study recommends from lowers the roll: the roll criterion
        # holds at least as often as with the gyro locked (the others it does not promise:
        # the gyro may reach its stops, the sway acceleration is not the gyro's)
        assert x["by_criterion_pct"]["rms_roll"] >= \
            locked["by_criterion_pct"]["rms_roll"] - 1e-6, name
    rec = ctrl["controllers"][ctrl["recommended"]]
    assert rec["time_domain"] is not None and rec["time_domain"]["run_points"] >= 1
    assert rec["operability_pct"] >= ctrl["controllers"]["locked"]["operability_pct"] - 1e-6


def test_the_size_answer_follows_its_table(quick_study):
    _, report = quick_study
    size = report["answers"]["size"]["operability"]
    ctrl = report["answers"]["controller"]["operability"]
    rows = size["rows"]
    masses = [r["flywheel_mass_kg"] for r in rows]
    assert masses == sorted(masses) and len(rows) == len(QUICK.operability_masses_kg) + 1
    target = size["target_pct"]
    for r in rows:
        if r["controller_pct"] is None:
            continue
        lo, hi = r["bounds_pct"] or [r["controller_pct"]] * 2
        assert r["reaches_target"] == (True if lo >= target else False if hi < target
                                       else None)
    first = next(r for r in rows if r["reaches_target"])
    assert size["lightest"] == first
    assert all(not r["reaches_target"] for r in rows[:rows.index(first)])
    # the recommended unit's row is the controller part's answer there
    unit = report["answers"]["size"]["recommended"]
    row = next(r for r in rows if r["recommended_unit"])
    assert row["flywheel_mass_kg"] == pytest.approx(unit["mass_kg"], rel=1e-12)
    assert row["controller_pct"] == ctrl["controllers"][size["controller"]]["operability_pct"]
    # the locked gyro ran at every flywheel, the heavier grid flywheel's unit whole aboard
    assert all(r["locked_pct"] is not None for r in rows)
    heavy = report["results"][mass_key(20.0, ("locked",), ctrl["tuned_in"], ctrl["unit_tag"])]
    assert heavy["unit"]["unit_mass_kg"] == pytest.approx(3.77 * 20.0, rel=1e-9)
    scenario = report["results"][NEED_KEY]["loading"]     # the scenario's 20 kg flywheel alone
    assert heavy["loading"]["displacement_kg"] == pytest.approx(
        scenario["displacement_kg"] - scenario["unit_mass_kg"] + 3.77 * 20.0, rel=1e-9)
    assert size["locked_meets_target"] == all(r["locked_pct"] >= target for r in rows)


# --------------------------------------------------------------------------- constructed
def _summary(o, lo=None, hi=None):
    return {"operability_pct": o, "bounds_pct": None if lo is None else [lo, hi]}


def _grid_results(pcts, rec_mass=2.0):
    """Results of a size grid with the time-domain ``nmpc`` recommended at ``rec_mass``."""
    config = StudyConfig(sites=(("A", 1.6),), operability_masses_kg=tuple(m for m, _ in pcts))
    tag, sea = f"{rec_mass:g}kg", "sea-a"
    unit = {"mass_kg": rec_mass, "radius_m": 0.1, "spin_rad_s": 900.0,
            "unit_mass_kg": 3.77 * rec_mass}
    results = {RECOMMENDATION: {"ok": True, "value": {
        "recommended": unit, "controller": {"name": "nmpc"}, "shown_tag": tag,
        "design_sea": "A"}},
        f"compare:{sea}@{tag}": {"ok": True, "value": {
            "tag": sea, "title": "A", "controllers": {"nmpc": {}, "locked": {}}}}}
    for m, (o, lo, hi) in pcts:
        u = {**unit, "mass_kg": m, "radius_m": 0.1 + 1e-3 * m, "unit_mass_kg": 3.77 * m}
        results[mass_key(m, ("locked", "nmpc"), sea, tag)] = {"ok": True, "value": {
            "unit": u, "controllers": {"locked": _summary(99.0), "nmpc": _summary(o, lo, hi)}}}
    for n, o in (("nmpc", 99.5), ("locked", 99.0)):
        results[controller_key(n, sea, tag)] = {"ok": True, "value": _summary(o, o, o)}
    return config, results, results[RECOMMENDATION]["value"]


def test_the_lightest_unit_is_the_first_whose_lower_bound_reaches_the_target():
    config, results, rec = _grid_results([(0.5, (94.0, 93.0, 94.5)),
                                          (1.0, (95.5, 94.9, 95.8)),
                                          (1.5, (96.0, 95.2, 96.5))], rec_mass=2.0)
    a = size_answer(config, results, rec)
    assert [r["reaches_target"] for r in a["rows"]] == [False, None, True, True]
    assert a["lightest"]["flywheel_mass_kg"] == 1.5
    assert "open" in a["statement"] and a["every_unit_reaches"] is False
    assert a["locked_meets_target"] is True and "does not size the gyro" in a["statement"]


def test_none_every_and_a_failed_part_are_said_so():
    config, results, rec = _grid_results([(0.5, (90.0, 89.0, 91.0))])
    results[controller_key("nmpc", "sea-a", "2kg")]["value"] = _summary(92.0, 91.0, 93.0)
    a = size_answer(config, results, rec)
    assert a["lightest"] is None and a["no_unit_reaches"] is True
    assert a["statement"].startswith("no unit on the grid reaches 95 %")
    config, results, rec = _grid_results([(0.5, (99.0, 98.0, 99.5))])
    a = size_answer(config, results, rec)
    assert a["every_unit_reaches"] is True and a["lightest"]["flywheel_mass_kg"] == 0.5
    config, results, rec = _grid_results([(0.5, (99.0, 98.0, 99.5)), (1.0, (99.0, 98, 99))])
    results[mass_key(0.5, ("locked", "nmpc"), "sea-a", "2kg")] = {
        "ok": False, "error": "boom", "value": None}
    a = size_answer(config, results, rec)
    assert a["rows"][0]["status"].startswith("failed: ") and "boom" in a["rows"][0]["status"]
    assert a["rows"][0]["controller_pct"] is None
    assert a["lightest"]["flywheel_mass_kg"] == 1.0 and "did not run" in a["statement"]


def test_the_bounds_count_the_deciding_states_not_run():
    from gyrostab.models.operability.criteria import Criterion
    from gyrostab.models.operability.spec import operation_from_dict

    crit = (Criterion("rms_roll", "rms_roll_deg", 2.0, "test"),)
    op = operation_from_dict({"route": {"legs": [
        {"name": "a", "site": "s", "course_deg": 0.0, "speed_m_s": 1.0, "share": 0.25},
        {"name": "b", "site": "s", "course_deg": 90.0, "speed_m_s": 1.0, "share": 0.75}]}})

    def leg(roll, route, p):
        holds = [r <= 2.0 for r in roll]
        return {"sea_states": {"rms_roll_deg": roll, "rms_lateral_acceleration_g": [0.0] * 3,
                               "gyro_stop_share": [0.0] * 3, "precession_std_deg": [1.0] * 3,
                               "route": route, "probability": p, "holds": holds,
                               "hs_m": [0.1] * 3, "period_s": [1.0] * 3, "period_kind": "tp",
                               "heading_deg": [90.0] * 3},
                "operability_pct": 0.0, "by_criterion_pct": {"rms_roll": 0.0},
                "only_failing_pct": {"rms_roll": 0.0}, "speed_m_s": 1.0,
                "calm_probability": 0.1}
    # leg a: 1.9 (deciding, holds, not run), 2.1 (deciding, fails, not run), 5 (far: proxy)
    # leg b: 1.9 run in the time domain, 2.1 not run, 0.5 far
    d = {"mode": "route", "controllers": {"nmpc": {
        "operability_pct": 50.0, "route": "td", "by_criterion_pct": {"rms_roll": 50.0},
        "time_domain": {"deciding_points": 4, "run_points": 1, "failed_points": 0},
        "by_leg": {"a": leg([1.9, 2.1, 5.0], ["proxy"] * 3, [0.3, 0.2, 0.4]),
                   "b": leg([1.9, 2.1, 0.5], ["time-domain", "proxy", "proxy"],
                            [0.1, 0.5, 0.3])}}}}
    s = summarise(d, "nmpc", op, crit, 1.5)
    lose = 0.25 * 0.3                      # a's 1.9 would fail
    gain = 0.25 * 0.2 + 0.75 * 0.5         # a's 2.1 and b's 2.1 would hold
    assert s["bounds_pct"] == pytest.approx([50.0 - 100 * lose, 50.0 + 100 * gain], abs=1e-9)
    assert s["time_domain"]["unrun_deciding_pct"] == pytest.approx(100 * (lose + gain))
    assert [x["leg"] for x in s["time_domain"]["states"]] == ["b"]
    assert s["time_domain"]["states"][0]["share_of_time_pct"] == pytest.approx(7.5)


def test_shares_print_without_passing_100_and_config_checks():
    assert pct(100.00000000000001) == 100.0 and pct(-1e-15) == 0.0
    assert pct_text(100.00000000000001) == "100"
    assert pct_text(99.9996) == "99.9996" and pct_text(99.94760067) == "99.948"
    for bad in ({"operability_target_pct": 0}, {"operability_target_pct": 101},
                {"operability_points": -1}, {"operability_masses_kg": ()},
                {"operability_record_s": 10.0}):
        with pytest.raises(Exception) as e:
            config_from_dict({**StudyConfig().to_dict(), **bad})
        assert "config.operability" in str(e.value)


def test_heavier_flywheels_run_only_when_no_lighter_unit_reaches_the_target():
    from gyrostab.studies.study.operability import heavier_keys, phase_keys

    config, results, rec = _grid_results([(0.5, (90.0, 89.0, 91.0))])
    config = StudyConfig(sites=config.sites, operability_masses_kg=(0.5, 5.0, 10.0))
    sea = results["compare:sea-a@2kg"]["value"]
    keys = phase_keys(config, [sea], "A", "2kg", "nmpc", 2.0)
    # every compared controller at the unit; the locked gyro at every grid flywheel, the
    # time-domain nmpc only at the one lighter than the recommended unit
    assert keys == [controller_key("nmpc", "sea-a", "2kg"), controller_key("locked", "sea-a",
                                                                             "2kg"),
                    mass_key(0.5, ("locked", "nmpc"), "sea-a", "2kg"),
                    mass_key(5.0, ("locked",), "sea-a", "2kg"),
                    mass_key(10.0, ("locked",), "sea-a", "2kg")]
    results[controller_key("nmpc", "sea-a", "2kg")]["value"] = _summary(92.0, 91.0, 93.0)
    assert heavier_keys(config, results, rec) == [mass_key(5.0, ("nmpc",), "sea-a", "2kg"),
                                                  mass_key(10.0, ("nmpc",), "sea-a", "2kg")]
    results[controller_key("nmpc", "sea-a", "2kg")]["value"] = _summary(96.0, 95.5, 96.5)
    assert heavier_keys(config, results, rec) == []

"""The full study's plan, recommendation and unit wiring, replayed from a real run.

``data/full_study_parts.json.gz`` holds every part value of a finished default study on
newt-stockholm (``gyrostab study``, the default :class:`StudyConfig`; written by
``tools/record_study_parts.py``). Here the study runs again through its own phases with each
part's physics replaced by its recorded value, while the study itself builds every part's
craft: so the full configuration's plan, its candidate units, its recommendation and the craft
every seas comparison and every damping run is handed are checked in seconds.
"""
import gzip
import json
from pathlib import Path

import pytest

from gyrostab.models.config.scenario import load_scenario
from gyrostab.studies.study import parts as study_parts
from gyrostab.studies.study import run as study
from gyrostab.studies.study.parts import PartResult, StudyConfig, config_from_dict, sea_tag
from gyrostab.studies.study.recommend import FRONT_CANDIDATE, front_comfortable, unit_factor

DATA = Path(__file__).parent / "data" / "full_study_parts.json.gz"


@pytest.fixture(scope="module")
def recorded():
    return json.loads(gzip.decompress(DATA.read_bytes()))


@pytest.fixture(scope="module")
def replayed(recorded, tmp_path_factory):
    """(report, [(part key, flywheel mass kg, other unit mass kg)]) of the replayed study."""
    seen, current = [], {}
    mp = pytest.MonkeyPatch()

    def replay(craft, config, *args):
        key = current["key"]
        seen.append((key, craft.gyro.mass, craft.gyro.unit_mass))
        return PartResult(key, recorded["parts"][key])

    real_run_part = study_parts.run_part

    def run_part(key, base, config):
        current["key"] = key
        return real_run_part(key, base, config)

    for kind in study_parts.PARTS:
        mp.setitem(study_parts.PARTS, kind, replay)
    mp.setattr("gyrostab.studies.batch.points.run_part", run_part)
    try:
        out = tmp_path_factory.mktemp("full-study")
        report = study.run_study(load_scenario(recorded["scenario"]), out, workers=1,
                                 quiet=True, config=StudyConfig())
    finally:
        mp.undo()
    return report, seen


def test_the_recording_is_of_todays_default_study(recorded):
    # a changed default configuration needs a new recording (tools/record_study_parts.py)
    assert config_from_dict(recorded["config"]) == StudyConfig()
    assert recorded["scenario"] == study.DEFAULT_SCENARIO


def test_the_full_study_recommends_what_it_recommended(recorded, replayed):
    report, seen = replayed
    assert report["answers"]["size"]["recommended"] == recorded["recommended"]
    assert report["answers"]["controller"]["recommended"] == recorded["controller"]
    assert {k for k, _, _ in seen} == set(recorded["parts"])


def test_every_full_study_sea_comparison_ran_the_recommended_unit(replayed):
    report, seen = replayed
    unit = report["answers"]["size"]["recommended"]
    tag = report["results"]["recommendation"]["shown_tag"]
    config = StudyConfig()
    at_unit = [(k, m, u) for k, m, u in seen if k.endswith(f"@{tag}")]
    seas = {k for k, _, _ in at_unit if k.startswith("compare:sea-")}
    assert seas == {f"compare:{sea_tag(site)}@{tag}" for site, _ in config.sites}
    damping = {k for k, _, _ in at_unit if k.startswith("damping:")}
    assert len(damping) == len(config.sites) * (1 + len(config.damping_scales))
    for key, mass, other in at_unit:
        assert mass == pytest.approx(unit["mass_kg"], rel=1e-12), key
        assert mass + other == pytest.approx(unit["unit_mass_kg"], rel=1e-12), key
    # the unit-independent parts ran the scenario's own gyro
    own = load_scenario(study.DEFAULT_SCENARIO).gyro.mass
    assert all(m == own for k, m, _ in seen if "@" not in k)


def test_the_fronts_grid_reaches_below_the_lightest_unit_it_offers(replayed):
    # the front's candidate (its lightest mass that holds and meets the comfort criterion in
    # every sea) lies inside the grid: a lighter mass of the grid was tried and does not
    report, _ = replayed
    config = StudyConfig()
    limit = report["answers"]["need"]["comfort"]["rms_roll_deg"]
    rows = [report["results"][study_parts.endurance_key(m)]["row"]
            for m in sorted(config.endurance_masses_kg)]
    good = [r["mass_kg"] for r in rows if front_comfortable(config, r, limit)]
    assert good and good[0] > rows[0]["mass_kg"]
    front = next(c for c in report["answers"]["size"]["candidates"]
                 if c["candidate"] == FRONT_CANDIDATE)
    assert front["unit_mass_kg"] == pytest.approx(good[0] * unit_factor(), rel=1e-9)
    assert report["answers"]["size"]["recommended"]["unit_mass_kg"] <= front["unit_mass_kg"]

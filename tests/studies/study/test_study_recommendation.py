"""The recommendation holds up: the recommended unit, rerun from study.json in each sea with the
recommended controller over a stationary record, meets the comfort criterion and holds."""
import dataclasses

import pytest

from gyrostab.models.config.scenario import load_scenario, replace
from gyrostab.models.craft import Craft
from gyrostab.studies.analyses.compare import compare
from gyrostab.studies.study import run as study
from gyrostab.studies.study.parts import QUICK, compare_case, sea_tag
from gyrostab.studies.study.recommend import gyro_changes

#: ``quick_study`` (tests/conftest.py) is shared with test_study.py.
pytestmark = pytest.mark.xdist_group("quick-study")


@pytest.mark.slow
def test_the_recommended_unit_meets_comfort_and_holds_when_rerun(tmp_path, shared_codesign):
    # a reduced study: the quick plan with the seas over stationary records (not 3 s runs),
    # sized for a relative standard error of 0.2 (a quarter of the study's 0.1 record: the
    # recommendation and its rerun are judged on the same record, whatever its length), and
    # without the damping sensitivity's other scales (it runs after the unit is chosen)
    config = dataclasses.replace(QUICK, sea_duration_s=None, sea_record_error=0.2,
                                 damping_scales=())
    report = study.run_study(load_scenario(study.DEFAULT_SCENARIO), tmp_path, workers=1,
                             quiet=True, config=config)
    answers = report["answers"]
    unit, name = answers["size"]["recommended"], answers["controller"]["recommended"]
    assert unit is not None and name is not None
    limit = answers["need"]["comfort"]["rms_roll_deg"]
    tag = report["results"]["recommendation"]["shown_tag"]
    craft = replace(load_scenario(study.DEFAULT_SCENARIO), gyro=gyro_changes(unit))
    for site, _ in config.sites:
        ran = report["results"][f"compare:{sea_tag(site)}@{tag}"]
        assert ran["gyro_mass_kg"] == pytest.approx(unit["mass_kg"], rel=1e-12)
        case, _ = compare_case(sea_tag(site), Craft.from_scenario(craft), config)
        m = compare(case, (name,), tuned="cached", spectral=False).controllers[name]
        assert m["held"] and m["lost_at_s"] is None
        assert m["roll_std_deg"] <= limit
        # the rerun is the study's own run: same seeds, same record
        assert m["roll_std_deg"] == pytest.approx(ran["controllers"][name]["roll_std_deg"],
                                                  rel=1e-6)


def test_every_sea_comparison_ran_the_recommended_unit(quick_study):
    _, report = quick_study
    unit = report["answers"]["size"]["recommended"]
    assert unit is not None and unit["unit_mass_kg"] > unit["mass_kg"]
    for k in ("mass_kg", "radius_m", "thickness_m", "spin_rad_s", "angular_momentum_Nms",
              "unit_mass_kg", "spin_loss_W", "spin_up_s"):
        assert unit[k] is not None and unit[k] > 0, k
    seas = [k for k in report["results"] if k.startswith("compare:sea-")]
    tag = report["results"]["recommendation"]["shown_tag"]
    assert seas and all(k.endswith(f"@{tag}") for k in seas)
    for k in seas:
        v = report["results"][k]
        assert v["gyro_mass_kg"] == pytest.approx(unit["mass_kg"], rel=1e-12)
        assert v["unit_mass_kg"] == pytest.approx(unit["unit_mass_kg"], rel=1e-12)
    assert report["answers"]["need"]["hull_passes_alone"] is False
    assert report["answers"]["need"]["required_kg_reduction_m"] > 0
    ds = report["answers"]["damping_sensitivity"]
    assert [e["scale"] for e in ds["scales"]] == [0.5, 1.0, 2.0]
    locked = [e["seas"][0]["locked_rms_roll_spectral_deg"] for e in ds["scales"]]
    assert locked[0] > locked[1] > locked[2]   # less damping, more roll
    assert report["answers"]["controller"]["recommended"] in report["results"][seas[0]][
        "controllers"]

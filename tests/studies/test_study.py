"""The main job: every linked file written, the report's numbers equal the JSON's, failures
recorded without stopping the study."""
import json
import re

import pytest

from gyrostab.models.scenario import load_scenario
from gyrostab.studies import study, study_parts
from gyrostab.studies.common import format_value
from gyrostab.studies.report import linked_files, render_markdown


@pytest.fixture(scope="module")
def quick_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    report = study.run_study(load_scenario(study.DEFAULT_SCENARIO), out, workers=1, quiet=True,
                             config=study.QUICK)
    return out, report


def test_writes_every_file_the_report_links(quick_study):
    out, report = quick_study
    for name in ("report.md", "report.html", "study.json"):
        assert (out / name).stat().st_size > 0
    files = linked_files(report)
    assert len(files) >= 6
    for f in files:
        assert (out / f).exists() and (out / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == len(files)


def test_report_numbers_equal_the_json(quick_study):
    out, _ = quick_study
    data = json.loads((out / "study.json").read_text())
    md = (out / "report.md").read_text()
    assert md == render_markdown(data)  # the Markdown is a pure rendering of the JSON
    lines = md.splitlines()
    checked, cursor = 0, 0
    for section in data["sections"]:
        for table in section["tables"]:
            head = "| " + " | ".join(table["headers"]) + " |"
            start = lines.index(head, cursor)
            cursor = start + 2 + len(table["rows"])
            for i, row in enumerate(table["rows"]):
                cells = [c.strip().replace("\\|", "|")
                         for c in re.split(r"(?<!\\)\|", lines[start + 2 + i])[1:-1]]
                assert cells == [format_value(row.get(c)) for c in table["columns"]]
                checked += 1
    assert checked > 30


def test_sections_present_and_sound(quick_study):
    _, report = quick_study
    ids = [s["id"] for s in report["sections"]]
    assert ids == ["stability", "sizing", "codesign", "comparison", "nmpc-stability", "endurance",
                   "replication"]
    assert all(not s.get("error") for s in report["sections"])
    assert all(t["ok"] for t in report["tasks"].values())
    static = report["results"]["sizing"]["static"]
    assert static["status"] == "optimal" and static["criteria_pass"] is True
    rows = [r for r in report["results"]["replication:sizing"]["rows"]]
    assert all(r["agrees"] for r in rows)
    end = next(s for s in report["sections"] if s["id"] == "endurance")
    front = end["data"]["front"]["pole"]
    assert len(front) == len(study.QUICK.endurance_masses_kg)


def test_a_failing_task_is_reported_and_the_study_goes_on(tmp_path, monkeypatch):
    def broken(*args):
        raise RuntimeError("co-design exploded")

    monkeypatch.setattr(study_parts, "task_codesign", broken)
    config = study.StudyConfig(disturbed_presets=(), sites=(), endurance_masses_kg=(),
                               replication_sections=("sizing",), sizing_front_points=3,
                               stability_presets=())
    report = study.run_study(load_scenario(study.DEFAULT_SCENARIO), tmp_path, workers=1,
                             quiet=True, config=config)
    assert report["tasks"]["codesign"]["ok"] is False
    sec = {s["id"]: s for s in report["sections"]}
    assert "co-design exploded" in sec["codesign"]["error"]
    assert not sec["stability"].get("error") and not sec["sizing"].get("error")
    assert "co-design exploded" in (tmp_path / "report.md").read_text()


def test_bad_output_folder_and_workers(tmp_path):
    from gyrostab.models.errors import ParameterError

    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ParameterError, match="--out"):
        study.run_study(load_scenario("newt-stockholm"), f, quiet=True)
    with pytest.raises(ParameterError, match="--workers"):
        study.run_study(load_scenario("newt-stockholm"), tmp_path / "d", workers=0, quiet=True)

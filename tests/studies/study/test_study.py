"""The main job: every linked file written, the report's numbers equal the JSON's, failures
recorded without stopping the study."""
import json
import re

import pytest

from gyrostab.models.config.scenario import load_scenario
from gyrostab.studies.cli.common import format_value
from gyrostab.studies.study import parts as study_parts
from gyrostab.studies.study import run as study
from gyrostab.studies.study.render import linked_files, render_markdown

#: ``quick_study`` (tests/conftest.py) is one quick study shared with test_study_engine.py.
pytestmark = pytest.mark.xdist_group("quick-study")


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
    assert ids == ["summary", "stability", "sizing", "codesign", "comparison", "damping",
                   "operability", "nmpc-stability", "endurance", "replication", "scenario",
                   "limits"]
    assert all(not s.get("error") for s in report["sections"])
    assert all(t["ok"] for t in report["tasks"].values())
    static = report["results"]["sizing"]["static"]
    assert static["status"] == "optimal" and static["criteria_pass"] is True
    rows = [r for r in report["results"]["replication:sizing"]["rows"]]
    assert all(r["agrees"] for r in rows)
    end = next(s for s in report["sections"] if s["id"] == "endurance")
    front = end["data"]["front"]["pole"]
    assert len(front) == len(study.QUICK.endurance_masses_kg)
    # the co-design passed its simulated check (refined if it had to be)
    cd = report["results"]["codesign"]
    assert cd["verified"] is True and cd["missed"] == []
    assert cd["verification"]["max_abs_precession_deg"] <= 70.0 * 1.02
    assert cd["iterations"][-1]["missed"] == []


def _section(report, sid):
    return next(s for s in report["sections"] if s["id"] == sid)


def _resolve(results, path):
    value = results[path[0]]
    for p in path[1:]:
        value = value[p]
    return value


def _md_section(md, sid):
    start = md.index(f'<a id="{sid}"></a>')
    end = md.find('<a id="', start + 1)
    return md[start:end if end > 0 else None]


def test_summary_numbers_equal_the_json(quick_study):
    out, _ = quick_study
    data = json.loads((out / "study.json").read_text())
    summary = _section(data, "summary")
    text = _md_section((out / "report.md").read_text(), "summary")
    numbers = summary["data"]["numbers"]
    assert len(numbers) >= 20
    for n in numbers:
        assert _resolve(data["results"], n["path"]) == n["value"], n["path"]
        assert format_value(n["value"]) in text, n
    # the headline numbers, read from the JSON by hand
    st = data["results"]["sizing"]["static"]
    rows = data["answers"]["size"]["candidates"]
    assert any(r["candidate"].startswith("criteria only")
               and r["flywheel_mass_kg"] == st["flywheel"]["mass_kg"] for r in rows)
    tag = data["results"]["recommendation"]["shown_tag"]
    locked = data["results"][f"compare:sea-lidingobron@{tag}"]["controllers"]["locked"]
    assert f"{format_value(locked['roll_std_deg'])} deg" in text
    unit = data["answers"]["size"]["recommended"]
    assert f"A {format_value(unit['unit_mass_kg'])} kg unit" in text


def test_summary_answers_the_three_questions_with_their_figures(quick_study):
    out, report = quick_study
    text = _section(report, "summary")["text"]
    files = set(linked_files(report))
    for question, figure in (("(a) Does this hull need a gyro?", "stability_gz.png"),
                             ("(b) Which unit?", "endurance_front.png"),
                             ("(c) Which controller?", "compare_sea-lidingobron.png")):
        block = next(b for b in text.split("\n\n") if question in b)
        assert figure in block and figure in files
    # the hull fails the criteria alone: that is answer (a), not a failed check
    assert "(a) Does this hull need a gyro?** Yes, for comfort" in text
    assert "A gyro does not fix a static stability failure; lowering KG by" in text
    assert _section(report, "summary")["failed"] == []
    assert not any("criteria" in c for c in _section(report, "summary")["checks_failed"])
    # a quick report says so in its title and first line
    md = (out / "report.md").read_text()
    assert "quick smoke run" in md.splitlines()[0] and "not answers" in md.splitlines()[0]
    assert md.splitlines()[2].startswith("A quick smoke run (`--quick`)")
    assert md.rstrip().splitlines()[-1].startswith(f"Exit status {report['exit_status']}")
    # the study's nmpc estimates the disturbance (the default since issue 13): the answer says
    # it needs no wave forecast (the preview's upper-bound caveat: tests/studies/
    # test_study_summary.py, on constructed results)
    block = next(b for b in text.split("\n\n") if "(c) Which controller?" in b)
    assert "is recommended" in block
    assert text.index("**(a)") < text.index("**(b)") < text.index("**(c)")
    md = (out / "report.md").read_text()
    assert md.index('<a id="summary"></a>') < md.index('<a id="stability"></a>')
    assert _section(report, "limits")["text"] in md


def test_the_scenario_appears_in_full(quick_study):
    out, report = quick_study
    md = _md_section((out / "report.md").read_text(), "scenario")

    def keys(d, prefix=""):
        for k, v in d.items():
            yield from keys(v, f"{prefix}{k}.") if isinstance(v, dict) else [f"{prefix}{k}"]

    all_keys = list(keys(report["scenario"]))
    assert len(all_keys) > 60
    for k in all_keys:
        assert f"| {k} | " in md, k
    assert "| vessel.hull | newt-round-bilge |" in md


def test_every_figure_is_titled_by_its_case(quick_study):
    _, report = quick_study
    captions = [f["caption"] for s in report["sections"] for f in s["figures"]]
    assert len(set(captions)) == len(captions)
    compare = {f["file"]: f["caption"] for f in _section(report, "comparison")["figures"]}
    assert "Lidingobron" in compare["compare_sea-lidingobron.png"]
    assert "thesis-disturbed-periodic-wave" in compare["compare_thesis-disturbed-periodic-wave.png"]
    for s in report["sections"]:
        for f in s["figures"]:
            assert "newt-stockholm" in f["caption"] or "preset" in f["caption"] \
                or "design-wave-hold" in f["caption"], f


def test_a_failing_task_is_reported_and_the_study_goes_on(tmp_path, monkeypatch, capsys):
    def broken(*args):
        raise RuntimeError("co-design exploded")

    monkeypatch.setitem(study_parts.PARTS, "codesign", broken)
    config = study.StudyConfig(disturbed_presets=(), sites=(), endurance_masses_kg=(),
                               replication_sections=("sizing",), sizing_front_points=3,
                               stability_presets=())
    report = study.run_study(load_scenario(study.DEFAULT_SCENARIO), tmp_path, workers=1,
                             quiet=False, config=config)
    # off a terminal the study writes a line per finished part, under its own name
    err = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("study")]
    done = [ln for ln in err if " parts done " in ln]
    # stability, sizing, codesign, replication:sizing and operability:need
    assert [ln.split()[1] for ln in done] == ["1/5", "2/5", "3/5", "4/5", "5/5"]
    assert any(": codesign FAILED" in ln for ln in done)
    assert any(": stability ok in " in ln for ln in done) and "elapsed" in done[-1]
    assert err[-1].startswith("study: 5 parts run (1 failed)")
    assert not any(ln.startswith("sweep") for ln in err)
    assert report["tasks"]["codesign"]["ok"] is False
    sec = {s["id"]: s for s in report["sections"]}
    assert "co-design exploded" in sec["codesign"]["error"]
    assert not sec["stability"].get("error") and not sec["sizing"].get("error")
    assert "co-design exploded" in (tmp_path / "report.md").read_text()


def test_a_failed_codesign_check_and_a_failed_part_say_failed(tmp_path, monkeypatch, capsys,
                                                              shared_codesign):
    def broken(*args):
        raise RuntimeError("sizing exploded")

    monkeypatch.setitem(study_parts.PARTS, "sizing", broken)
    config = study.StudyConfig(disturbed_presets=(), sites=(), endurance_masses_kg=(),
                               replication_sections=(), stability_presets=(),
                               codesign_refinements=0)
    report = study.run_study(load_scenario(study.DEFAULT_SCENARIO), tmp_path, workers=1,
                             quiet=True, config=config)
    data = json.loads((tmp_path / "study.json").read_text())
    cd = data["results"]["codesign"]
    # without a refinement the design misses its 70 deg precession limit in the simulator
    assert cd["verified"] is False
    prec = next(m for m in cd["missed"] if m["name"] == "precession_limit")
    assert prec["limit"] == 70.0 and prec["value"] > 70.0
    assert prec["value"] == cd["verification"]["max_abs_precession_deg"]
    sec = {s["id"]: s for s in data["sections"]}
    assert sec["codesign"]["failed"] and "not verified" in sec["codesign"]["failed"][0]
    failed = sec["summary"]["checks_failed"]
    assert any(f.startswith("co-design: FAILED its simulated check") for f in failed)
    assert "part sizing: failed: RuntimeError: sizing exploded" in failed
    text = sec["summary"]["text"]
    assert "**Tool checks: 2 FAILED**" in text and "sizing exploded" in text
    assert "(c) Which controller?** Not run" in text
    md = (tmp_path / "report.md").read_text()
    assert "**FAILED check:** co-design" in md
    # the command's summary lines say FAILED for the summary and the co-design, never ok
    from gyrostab.studies.cli.main import main

    monkeypatch.setattr(study, "run_study", lambda *a, **k: report)
    assert main(["study", "--out", str(tmp_path / "again")]) == 1  # a part failed, not verified
    lines = capsys.readouterr().out.splitlines()
    assert lines[-1].startswith("study: FAILED (part sizing failed; the co-design failed its "
                                "simulated check (verified: false))")
    line = next(ln for ln in lines if ln.strip().startswith("Dynamic co-design"))
    assert ": FAILED: co-design not verified" in line
    assert next(ln for ln in lines if "Summary: the answers" in ln).strip().startswith(
        "Summary: the answers: FAILED: part sizing: failed")


def test_bad_output_folder_and_workers(tmp_path):
    from gyrostab.models.errors import ParameterError

    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ParameterError, match="--out"):
        study.run_study(load_scenario("newt-stockholm"), f, quiet=True)
    with pytest.raises(ParameterError, match="--workers"):
        study.run_study(load_scenario("newt-stockholm"), tmp_path / "d", workers=0, quiet=True)


def _tuning_records(value):
    """Every ``tuning`` entry (controller -> its record) anywhere in a part's value."""
    if isinstance(value, dict):
        for k, v in value.items():
            if k == "tuning" and isinstance(v, dict):
                yield from (r for r in v.values() if isinstance(r, dict) and "budget" in r)
            else:
                yield from _tuning_records(v)
    elif isinstance(value, list):
        for v in value:
            yield from _tuning_records(v)


def test_every_family_was_tuned_with_the_same_budget(quick_study):
    from gyrostab.studies.tuning.tune import DEFAULT_BUDGET

    out, _ = quick_study
    data = json.loads((out / "study.json").read_text())
    records = [r for v in data["results"].values() for r in _tuning_records(v)]
    by_family = {}
    for r in records:
        by_family.setdefault(r["tuned_as"], set()).add(r["budget"])
    assert records and all(b == {DEFAULT_BUDGET} for b in by_family.values()), by_family


def test_the_front_runs_the_craft_in_a_design_sea_and_its_own_seas(quick_study):
    _, report = quick_study
    for m in study.QUICK.endurance_masses_kg:
        v = report["results"][study_parts.endurance_key(m)]
        sea = v["design"]["design_sea"]
        assert sea["kind"] == "regular" and sea["height_m"] > 0 and sea["why"]
        assert sea["period_s"] == pytest.approx(2.33, abs=0.01)    # NEWT's roll resonance
        assert v["design"]["preset"] == study.DEFAULT_SCENARIO
        row = v["row"]
        assert row["unit_mass_kg"] > row["mass_kg"]                # the whole unit aboard
        for site, _ in study.QUICK.sites:
            assert f"{study_parts.sea_tag(site)}.pole.held" in row
    front = next(s for s in report["sections"] if s["id"] == "endurance")["data"]
    assert front["design_sea"]["kind"] == "regular"
